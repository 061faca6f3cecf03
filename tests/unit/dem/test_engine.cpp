// Engine behaviour on packings: servo walls, stability detection, determinism, measures.
#include "dem/engine.hpp"
#include "dem/measures.hpp"
#include "particles/loose_cloud.hpp"

#include "core/error.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace p2f;
using namespace p2f::dem;
using Catch::Detail::Approx;

namespace {

particles::Packing cloud(std::int64_t n, bool bidisperse, std::uint64_t seed = 5) {
  particles::PsdParams psd;
  if (bidisperse) {
    psd.kind = particles::PsdKind::bidisperse;
    psd.fine_mass_ratio = 0.3;
  } else {
    psd.kind = particles::PsdKind::monodisperse;
    psd.diameter = 1e-3;
  }
  particles::LooseCloudParams c;
  c.n = n;
  c.seed = seed;
  c.porosity = 0.7;
  return particles::make_loose_cloud(psd, c);
}

WallParams all_servo(Real stress, Real max_velocity) {
  WallParams w;
  for (auto& f : w.faces) {
    f.mode = WallMode::stress;
    f.target_stress = stress;
    f.max_velocity = max_velocity;
  }
  return w;
}

/// Engine on a loose cloud under isotropic servo walls, friction 0.3 rad.
DemEngine servo_engine(std::int64_t n, Real stress, int threads = 0, bool bidisperse = false) {
  particles::Packing p = cloud(n, bidisperse);
  particles::Material mat;
  mat.friction_angle = 0.3;
  DemParams params;
  params.threads = threads;
  return DemEngine(std::move(p.spheres), p.box, mat, params, all_servo(stress, 1.0));
}

/// A 400-sphere packing compressed to 10 kPa (computed once, shared by the tests).
const DemEngine& compressed_packing() {
  static const DemEngine e = [] {
    DemEngine engine = servo_engine(400, 1e4);
    const Status s = engine.run(20000);
    if (!s.ok()) throw RunError(s.message);
    return engine;
  }();
  return e;
}

}  // namespace

TEST_CASE("dem: servo walls bring a packing to the target stress and the Love-Weber stress agrees", "[dem][slow]") {
  const Real target = 1e4;
  const DemEngine& e = compressed_packing();
  const DemMeasures m = measure(e);
  INFO("porosity " << m.porosity << ", unbalanced " << m.unbalanced_force << ", Z " << m.coordination
                   << ", steps " << e.step_count() << ", rebuilds " << e.n_rebuilds());
  for (int w = 0; w < n_walls; ++w) {
    INFO("wall " << wall_name(w));
    // 0.5 %: the servo's residual error once the sample has come to rest (unbalanced < 1e-2).
    CHECK(m.wall_stress[static_cast<std::size_t>(w)] == Approx(target).epsilon(0.005));
  }
  // Love-Weber against the boundary: equal at static equilibrium up to the unbalanced force.
  for (int a = 0; a < 3; ++a) CHECK(m.stress(a, a) == Approx(target).epsilon(0.01));
  // Off-diagonal terms are not zero in a 400-sphere sample (frictionless walls balance moments
  // through offset force centroids), but small.
  CHECK(std::abs(m.stress(0, 1)) < 0.1 * target);
  CHECK(m.mean_stress == Approx(target).epsilon(0.01));
  CHECK(m.unbalanced_force < 0.01);
  CHECK(m.coordination > 3.0);
  CHECK(m.porosity < 0.5);
  // sigma / E = 1e-3: the strongest force chains overlap by a few percent of the radius.
  CHECK(m.max_overlap_ratio < 0.05);
}

TEST_CASE("dem: a run at three times the critical time step stops as unstable, without NaN", "[dem][slow]") {
  const DemEngine& e = compressed_packing();
  const Real critical = e.critical_time_step();
  particles::ParticleSet spheres = e.particles();
  particles::Material mat = e.material();
  DemParams p = e.params();
  p.time_step = 3.0 * critical;
  p.damping = 0.0;
  DemEngine fast(std::move(spheres), e.walls().box, mat, p);
  const Status s = fast.run(2000);
  INFO("critical " << critical << " new critical " << fast.critical_time_step() << " dt " << fast.time_step()
       << " contacts " << fast.n_contacts() << " energy " << fast.energy().total() << " budget " << fast.energy().budget());
  REQUIRE_FALSE(s.ok());
  CHECK(s.code == StatusCode::unstable);
  CHECK_THAT(s.message, Catch::Contains("unstable") && Catch::Contains("critical"));
  for (std::size_t i = 0; i < fast.particles().n(); ++i) {
    REQUIRE(fast.particles().position[i].allFinite());
    REQUIRE(fast.particles().velocity[i].allFinite());
  }
  CHECK(fast.step_count() < 2000);
  // The same state at the automatic step (0.5 x critical) stays stable.
  p.time_step = 0.0;
  DemEngine slow(e.particles(), e.walls().box, mat, p);
  CHECK(slow.run(2000).ok());
}

TEST_CASE("dem: the trajectory is bit-identical for 1, 2 and 3 threads", "[dem][slow]") {
  DemEngine one = servo_engine(500, 1e4, 1, true);
  DemEngine two = servo_engine(500, 1e4, 2, true);
  DemEngine three = servo_engine(500, 1e4, 3, true);
  REQUIRE(one.run(6000).ok());
  REQUIRE(two.run(6000).ok());
  REQUIRE(three.run(6000).ok());
  REQUIRE(one.n_contacts() > 100);
  bool same = true;
  for (std::size_t i = 0; i < one.particles().n(); ++i) {
    same = same && one.particles().position[i] == two.particles().position[i] &&
           one.particles().position[i] == three.particles().position[i] &&
           one.particles().angular_velocity[i] == two.particles().angular_velocity[i];
  }
  CHECK(same);
  CHECK(one.walls().box.hi == two.walls().box.hi);
}

TEST_CASE("dem: without damping or friction the energy balance closes", "[dem][slow]") {
  // Conservative run (no damping, frictionless): kinetic + elastic = initial + wall work up to
  // the leapfrog's O(dt^2) oscillation; 1 % at 0.2 x the critical step.
  const DemEngine& packed = compressed_packing();
  particles::Material mat = packed.material();
  mat.friction_angle = 0.0;
  DemParams params;
  params.damping = 0.0;
  params.time_step_safety = 0.2;
  WallParams w;
  w.faces[z_max].mode = WallMode::velocity;
  w.faces[z_max].velocity = -0.01;
  DemEngine e(packed.particles(), packed.walls().box, mat, params, w);
  REQUIRE(e.run(5000).ok());
  const EnergyBalance b = e.energy();
  REQUIRE(b.work_in > 0.0);
  INFO("contacts " << e.n_contacts() << ", work in " << b.work_in << ", total " << b.total());
  REQUIRE(e.n_contacts() > 20);
  CHECK(b.total() == Approx(b.budget()).epsilon(0.01));
}

TEST_CASE("dem: every engine feature at once on 120 spheres stays finite and within its energy budget", "[dem]") {
  // The sanitizer suite's pass through the whole engine (the [slow] tests cover the physics):
  // growth, servo and moving walls, wall friction, gravity, external forces, rebuilds.
  particles::Packing p = cloud(120, true, 3);
  particles::Material mat;
  DemParams params;
  params.gravity = Vec3(0, 0, -9.81);
  params.threads = 2;
  WallParams w = all_servo(1e3, 1.0);
  w.faces[x_min].mode = WallMode::fixed;
  w.faces[z_min].mode = WallMode::velocity;
  w.faces[z_min].velocity = 0.001;
  w.friction_angle = 0.2;
  DemEngine e(std::move(p.spheres), p.box, mat, params, w);
  e.particles().external_force[0] = Vec3(1e-6, 0, 0);
  for (int k = 0; k < 3000; ++k) {
    if (k % 10 == 0 && k < 1500) e.scale_radii(1.001);
    const Status st = e.step();
    INFO(st.message);
    REQUIRE(st.ok());
  }
  const DemMeasures m = measure(e);
  CHECK(e.n_rebuilds() > 1);
  CHECK(std::isfinite(m.mean_stress));
  CHECK(m.porosity < 0.7);
  const EnergyBalance b = e.energy();
  CHECK(b.total() <= b.budget());
}

TEST_CASE("dem: growth work enters the energy budget", "[dem]") {
  particles::Packing p = cloud(200, false);
  particles::Material mat;
  DemParams params;
  DemEngine e(std::move(p.spheres), p.box, mat, params);
  for (int k = 0; k < 3000; ++k) {
    if (k % 10 == 0) e.scale_radii(1.0005);
    const Status st = e.step();
    INFO(st.message);
    REQUIRE(st.ok());
  }
  const EnergyBalance b = e.energy();
  REQUIRE(e.n_contacts() > 20);
  CHECK(b.work_in > 0.0);
  CHECK(b.total() <= b.budget() * 1.05);
}

TEST_CASE("dem: bad parameters are input errors naming the key", "[dem]") {
  DemParams p;
  p.time_step_safety = 1.5;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("dem.time_step_safety") && Catch::Contains("(0, 1]"));
  WallParams w;
  w.faces[y_max].servo_gain = 0.0;
  CHECK_THROWS_WITH(w.validate(), Catch::Contains("walls.y_max.servo_gain"));
  particles::Material m;
  m.stiffness_ratio = -1;
  CHECK_THROWS_WITH(m.validate(), Catch::Contains("material.stiffness_ratio"));
}

TEST_CASE("dem: contact forces computed ahead give the same step; a change in between is refused",
          "[dem]") {
  // compute_contact_forces() before step() (the coupled cycle's two threads) is the same step to
  // the last bit. The pass advances the tangential history, so it cannot be redone: changing
  // what it depends on before the step, or a snapshot of that half-done step, is an error.
  const DemEngine& packed = compressed_packing();
  DemEngine plain = packed, ahead = packed;
  for (int k = 0; k < 50; ++k) {
    REQUIRE(plain.step().ok());
    ahead.compute_contact_forces();
    REQUIRE(ahead.step().ok());
  }
  CHECK(ahead.particles().position == plain.particles().position);
  CHECK(ahead.particles().velocity == plain.particles().velocity);
  CHECK(ahead.particles().angular_velocity == plain.particles().angular_velocity);
  CHECK(ahead.walls().box.hi == plain.walls().box.hi);

  ahead.compute_contact_forces();
  CHECK_THROWS_AS(ahead.set_friction_angle(0.05), RunError);
  CHECK_THROWS_AS(ahead.scale_radii(1.001), RunError);
  CHECK_THROWS_AS(ahead.wall_params(), RunError);
  CHECK_THROWS_AS(ahead.invalidate_neighbours(), RunError);
  CHECK_THROWS_WITH(ahead.snapshot(), Catch::Contains("snapshot between compute_contact_forces() and step()"));
  REQUIRE(ahead.step().ok());  // consumed: allowed again
  REQUIRE(plain.step().ok());
  CHECK(ahead.particles().position == plain.particles().position);
  CHECK_NOTHROW(ahead.set_friction_angle(0.05));
  CHECK_NOTHROW(ahead.snapshot());
}
