// The periodic cell (dem/periodic_cell.hpp): minimum-image candidate pairs against the brute
// force for every combination of periodic axes and size ratio; a sphere leaving through one face
// comes back through the other with its contacts and momentum; the Love-Weber stress of a
// compressed periodic lattice against the analytic value, also while the cell compresses it;
// the stress servo of the cell (isotropic, oedometric); periodic runs restart bit for bit; and
// the inputs a periodic cell cannot take are refused.
#include "core/error.hpp"
#include "dem/broad_phase.hpp"
#include "dem/engine.hpp"
#include "dem/engine_state.hpp"
#include "dem/measures.hpp"

#include <catch2/catch.hpp>

#include <random>
#include <sstream>

using namespace p2f;
using namespace p2f::dem;

namespace {

particles::Material glass() {
  particles::Material m;
  m.density = 2500;
  m.young_modulus = 1e7;
  m.friction_angle = 0.5;
  return m;
}

DemParams no_gravity() {
  DemParams p;
  p.gravity = Vec3::Zero();
  p.damping = 0.0;
  return p;
}

}  // namespace

TEST_CASE("dem: periodic candidate pairs are the brute-force nearest-image pairs", "[dem][periodic]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<Real> u(0.0, 1.0);
  std::size_t across = 0;
  for (Real ratio : {1.0, 6.0})
    for (int axes = 1; axes < 8; ++axes) {
      std::vector<Vec3> x;
      std::vector<Real> r;
      for (int i = 0; i < 1200; ++i) {
        x.emplace_back(u(rng), u(rng), u(rng));
        r.push_back((u(rng) < 0.05 ? ratio : 1.0) * 0.012 * (1.0 + 0.2 * u(rng)));
      }
      const Vec3 period((axes & 1) ? 1.0 : 0.0, (axes & 2) ? 1.0 : 0.0, (axes & 4) ? 1.0 : 0.0);
      const CandidatePairs fast = find_candidate_pairs_periodic(x, r, 0.002, Vec3::Zero(), period, 2);
      const CandidatePairs slow = find_candidate_pairs_brute_force(x, r, 0.002, period);
      const CandidatePairs walled = find_candidate_pairs(x, r, 0.002, 1);
      INFO("size ratio " << ratio << ", periodic axes mask " << axes);
      CHECK(fast.first == slow.first);
      CHECK(fast.second == slow.second);
      CHECK(fast.size() >= walled.size());
      across += fast.size() - walled.size();
    }
  CHECK(across > 50);  // pairs across the faces were found
}

TEST_CASE("dem: a sphere leaving through a periodic face comes back with its contact and momentum", "[dem][periodic]") {
  // A compressed chain of 10 spheres closed through the x faces of a periodic cell (each
  // overlaps its neighbours by d0, the last one the first across the face: an equilibrium),
  // drifting along +x through the faces, neighbours sliding against each other along z
  // (alternating velocities: the tangential springs load). Frictional, undamped, no gravity.
  const int n = 10;
  const Real a = 1e-3, r = 0.5e-3 + 0.5e-6;
  const Box box{Vec3::Zero(), Vec3(n * a, 5e-3, 5e-3)};
  particles::ParticleSet s;
  for (int i = 0; i < n; ++i) {
    s.add(Vec3((i + 0.5) * a, 2.5e-3, 2.5e-3), r);
    s.velocity[static_cast<std::size_t>(i)] = Vec3(0.5, 0.0, i % 2 ? 2e-4 : -2e-4);
  }
  DemEngine e(s, box, glass(), no_gravity(), {}, {true, true, true});
  auto momentum = [&] {
    Vec3 p = Vec3::Zero();
    for (std::size_t i = 0; i < e.particles().n(); ++i) p += e.particles().mass[i] * e.particles().velocity[i];
    return p;
  };
  const Vec3 momentum0 = momentum();
  bool kept = true;
  Real shear = 0;
  for (int k = 0; k < 1000; ++k) {  // the last sphere crosses the face after ~300 steps
    REQUIRE(e.step().ok());
    kept = kept && e.n_contacts() == static_cast<std::size_t>(n);
  }
  for (std::size_t q = 0; q < e.contacts().size(); ++q) shear = std::max(shear, e.contacts().shear[q].norm());
  CHECK(kept);  // the ten contacts, the one across the face included, held throughout
  CHECK(shear > 0);
  const auto& ix = e.cell().image_x;
  CHECK(std::any_of(ix.begin(), ix.end(), [](int k) { return k == 1; }));  // through the face and back in
  // Contact forces are equal and opposite, so momentum is conserved to round-off.
  CHECK((momentum() - momentum0).norm() < 1e-12 * momentum0.norm());
  for (std::size_t i = 0; i < e.particles().n(); ++i) {
    CHECK(e.particles().position[i].x() < box.hi.x() + 1e-4);  // back in the cell
    CHECK(e.cell().unwrapped(i, e.particles().position[i]).x() > s.position[i].x());
  }
}

TEST_CASE("dem: the Love-Weber stress of a compressed periodic simple cubic lattice is the analytic one",
          "[dem][periodic]") {
  // n^3 spheres of radius r on a lattice of spacing a < 2r, periodic: every sphere has 6
  // contacts of overlap d = 2r - a, each pushing with k_n d along the axis. sigma_xx = sigma_yy =
  // sigma_zz = k_n d a / a^3 per sphere, no shear stress; the contacts across the faces are
  // found (3 n^3 pairs).
  const int n = 5;
  const Real a = 1e-3, r = 0.501e-3;
  particles::ParticleSet s;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) s.add(a * Vec3(i + 0.5, j + 0.5, k + 0.5), r);
  const Box box{Vec3::Zero(), Vec3::Constant(n * a)};
  DemEngine e(s, box, glass(), no_gravity(), {}, {true, true, true});
  const DemMeasures m = measure(e);
  REQUIRE(m.n_contacts == static_cast<std::size_t>(3 * n * n * n));
  Real kn = 0;
  for (std::size_t q = 0; q < e.contacts().size(); ++q)
    if (e.contacts().overlap[q] > 0) kn = e.contacts().stiffness[q];
  const Real expected = kn * (2 * r - a) * a / (a * a * a);
  for (int x = 0; x < 3; ++x) {
    CHECK(m.stress(x, x) == Approx(expected).epsilon(1e-12));
    for (int y = 0; y < 3; ++y)
      if (x != y) CHECK(std::abs(m.stress(x, y)) < 1e-12 * expected);
  }
  CHECK(m.n_wall_contacts == 0);
}

TEST_CASE("dem: a periodic run restarts bit for bit", "[dem][periodic]") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<Real> u(0.0, 1.0);
  particles::ParticleSet s;
  const Real L = 8e-3;
  const Vec3 period(L, 0, L);
  while (s.n() < 300) {  // random, not overlapping (nearest images), then set moving
    const Vec3 x(u(rng) * L, 0.6e-3 + u(rng) * (L - 1.2e-3), u(rng) * L);
    const Real r = 0.4e-3 * (1 + 0.3 * u(rng));
    bool free = true;
    for (std::size_t i = 0; i < s.n() && free; ++i) {
      Vec3 d = x - s.position[i];
      for (int a = 0; a < 3; ++a)
        if (period[a] > 0) d[a] -= period[a] * std::nearbyint(d[a] / period[a]);
      free = d.norm() > r + s.radius[i];
    }
    if (!free) continue;
    s.add(x, r);
    s.velocity.back() = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
  }
  DemParams p = no_gravity();
  p.damping = 0.1;
  const Box box{Vec3::Zero(), Vec3::Constant(L)};
  DemEngine whole(s, box, glass(), p, {}, {true, false, true});  // walls on y only
  for (int k = 0; k < 600; ++k) REQUIRE(whole.step().ok());
  DemEngine half(s, box, glass(), p, {}, {true, false, true});
  for (int k = 0; k < 300; ++k) REQUIRE(half.step().ok());
  DemEngine resumed = DemEngine::restore(half.snapshot());
  for (int k = 0; k < 300; ++k) REQUIRE(resumed.step().ok());
  CHECK(first_difference(whole.snapshot(), resumed.snapshot()) == "");
  // Spheres crossed the periodic faces, and the walled axis kept its walls.
  const auto& c = whole.cell();
  CHECK(std::any_of(c.image_x.begin(), c.image_x.end(), [](int k) { return k != 0; }));
  CHECK(std::all_of(c.image_y.begin(), c.image_y.end(), [](int k) { return k == 0; }));
}

TEST_CASE("dem: a periodic cell refuses gravity along it, moving walls on it and a cell too small", "[dem][periodic]") {
  particles::ParticleSet s;
  s.add(Vec3(1e-3, 1e-3, 1e-3), 0.4e-3);
  const Box box{Vec3::Zero(), Vec3::Constant(10e-3)};
  DemParams down;
  down.gravity = Vec3(0, 0, -9.81);
  CHECK_THROWS_WITH(DemEngine(s, box, glass(), down, {}, {false, false, true}),
                    Catch::Contains("component along the periodic axis z"));
  CHECK_NOTHROW(DemEngine(s, box, glass(), down, {}, {true, true, false}));
  WallParams w;
  w.faces[static_cast<std::size_t>(x_min)].mode = WallMode::stress;
  w.faces[static_cast<std::size_t>(x_min)].target_stress = 1e3;
  CHECK_THROWS_WITH(DemEngine(s, box, glass(), no_gravity(), w, {true, false, false}),
                    Catch::Contains("walls.x_min.mode: the x axis is periodic, it has no wall; its cell edge follows walls.x_max"));
  particles::ParticleSet big;
  big.add(Vec3(1e-3, 1e-3, 1e-3), 3e-3);
  CHECK_THROWS_WITH(DemEngine(big, box, glass(), no_gravity(), {}, {true, true, true}),
                    Catch::Contains("below twice the largest contact reach"));
}

TEST_CASE("dem: a periodic lattice compressed by the cell keeps the analytic stress", "[dem][periodic]") {
  // The cell's edges shrink at an imposed rate (walls.<axis>_max velocity < 0); the spheres
  // follow affinely, so a simple cubic lattice stays one, every sphere's forces cancel, and the
  // stress is the analytic k_n d a / a^3 at the current spacing a = L / n, d = 2 r - a.
  const int n = 5;
  const Real a0 = 1e-3, r = 0.5e-3;
  particles::ParticleSet s;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) s.add(a0 * Vec3(i + 0.5, j + 0.5, k + 0.5), r);
  WallParams w;
  for (Wall f : {x_max, y_max, z_max}) {
    w.faces[static_cast<std::size_t>(f)].mode = WallMode::velocity;
    w.faces[static_cast<std::size_t>(f)].velocity = -1e-3;  // m/s
  }
  DemEngine e(s, Box{Vec3::Zero(), Vec3::Constant(n * a0)}, glass(), no_gravity(), w, {true, true, true});
  for (int k = 0; k < 400; ++k) {
    const Status st = e.step();
    INFO(st.message);
    REQUIRE(st.ok());
  }
  const Real L = e.walls().box.size().x();
  REQUIRE(L < n * a0 * (1 - 1e-4));  // compressed by ~4e-4 of the edge
  CHECK(e.cell().period.x() == L);
  // The forces are those of the last force pass, one step before the last compression.
  const Real L_forces = L + 1e-3 * e.time_step();
  const Real a = L_forces / n;
  const DemMeasures m = measure(e);
  REQUIRE(m.n_contacts == static_cast<std::size_t>(3 * n * n * n));
  Real kn = 0, d = 0;
  for (std::size_t q = 0; q < e.contacts().size(); ++q)
    if (e.contacts().overlap[q] > 0) {
      kn = e.contacts().stiffness[q];
      d = e.contacts().overlap[q];
    }
  // Every contact has the lattice's overlap (positions round to ~1e-12 of d; 1e-9 leaves room for
  // the 400 affine maps' roundings)...
  for (std::size_t q = 0; q < e.contacts().size(); ++q)
    if (e.contacts().overlap[q] > 0) REQUIRE(e.contacts().overlap[q] == Approx(d).epsilon(1e-9));
  CHECK(d == Approx(2 * r - a).epsilon(1e-6));  // (the time step of the last pass is not exactly known here)
  // ... and the measure pairs those forces with the current branch vectors and volume.
  const Real now = L / n;
  const Real expected = kn * d * now / (now * now * now);
  for (int x = 0; x < 3; ++x) {
    CHECK(m.stress(x, x) == Approx(expected).epsilon(1e-9));
    for (int y = 0; y < 3; ++y)
      if (x != y) CHECK(std::abs(m.stress(x, y)) < 1e-9 * expected);
  }
  CHECK(e.cell().strain_rate.x() == Approx(-1e-3 / L_forces).epsilon(1e-9));
  // Still a lattice: every sphere where the affine map puts it.
  Real off = 0;
  const Real spacing = L / n;
  for (std::size_t i = 0; i < e.particles().n(); ++i) {
    const Vec3 x = e.particles().position[i];
    for (int c = 0; c < 3; ++c) off = std::max(off, std::abs(x[c] / spacing - std::floor(x[c] / spacing) - 0.5));
  }
  CHECK(off < 1e-9);
}

TEST_CASE("dem: a periodic cell servoed to isotropic and oedometric stress reaches it", "[dem][periodic]") {
  // A jittered simple cubic lattice of 216 spheres, frictional, damped; the servo of the max
  // faces drives the edges to the target normal stresses (Love-Weber, compressive positive).
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<Real> u(-1.0, 1.0);
  const int n = 6;
  const Real a = 1e-3;
  particles::ParticleSet s;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) s.add(a * (Vec3(i + 0.5, j + 0.5, k + 0.5) + 0.02 * Vec3(u(rng), u(rng), u(rng))), 0.49e-3 * (1 + 0.02 * u(rng)));
  DemParams p = no_gravity();
  p.damping = 0.3;
  const Box box{Vec3::Zero(), Vec3::Constant(n * a)};
  for (bool oedometric : {false, true}) {
    INFO((oedometric ? "oedometric" : "isotropic"));
    WallParams w;
    for (Wall f : {x_max, y_max, z_max}) {
      if (oedometric && f != z_max) continue;
      w.faces[static_cast<std::size_t>(f)].mode = WallMode::stress;
      w.faces[static_cast<std::size_t>(f)].target_stress = 2e4;
    }
    DemEngine e(s, box, glass(), p, w, {true, true, true});
    for (int k = 0; k < 30000; ++k) {
      const Status st = e.step();
      INFO(st.message);
      REQUIRE(st.ok());
    }
    const DemMeasures m = measure(e);
    INFO("stress diagonal " << m.stress.diagonal().transpose() << ", edges " << e.walls().box.size().transpose());
    CHECK(m.stress(2, 2) == Approx(2e4).epsilon(0.02));
    CHECK(e.cell().stress.z() == Approx(m.stress(2, 2)).epsilon(1e-9));  // the servo reads the same stress
    if (oedometric) {
      CHECK(e.walls().box.size().x() == n * a);  // lateral edges fixed
      CHECK(e.walls().box.size().y() == n * a);
    } else {
      CHECK(m.stress(0, 0) == Approx(2e4).epsilon(0.02));
      CHECK(m.stress(1, 1) == Approx(2e4).epsilon(0.02));
    }
  }
}

TEST_CASE("dem: a servoed periodic run restarts bit for bit", "[dem][periodic]") {
  const int n = 5;
  const Real a = 1e-3;
  particles::ParticleSet s;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) s.add(a * Vec3(i + 0.5, j + 0.5, k + 0.5 + 0.03 * ((i + j) % 2)), 0.495e-3);
  WallParams w;
  w.faces[static_cast<std::size_t>(z_max)].mode = WallMode::stress;
  w.faces[static_cast<std::size_t>(z_max)].target_stress = 1e4;
  w.faces[static_cast<std::size_t>(x_max)].mode = WallMode::velocity;
  w.faces[static_cast<std::size_t>(x_max)].velocity = -2e-3;
  DemParams p = no_gravity();
  p.damping = 0.2;
  const Box box{Vec3::Zero(), Vec3::Constant(n * a)};
  DemEngine whole(s, box, glass(), p, w, {true, true, true});
  for (int k = 0; k < 2000; ++k) REQUIRE(whole.step().ok());
  DemEngine half(s, box, glass(), p, w, {true, true, true});
  for (int k = 0; k < 1000; ++k) REQUIRE(half.step().ok());
  DemEngine resumed = DemEngine::restore(half.snapshot());
  for (int k = 0; k < 1000; ++k) REQUIRE(resumed.step().ok());
  CHECK(first_difference(whole.snapshot(), resumed.snapshot()) == "");
  CHECK(whole.walls().box.size().x() < n * a);
  CHECK(whole.cell().stress.z() > 0);
}
