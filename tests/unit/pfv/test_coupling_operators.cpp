// Fluid forces, volume rates and transient pressure solves on the pore mesh (docs/model.md
// sections 4, 6 and 7).
#include "core/error.hpp"
#include "particles/loose_cloud.hpp"
#include "pfv/fluid_forces.hpp"
#include "pfv/permeability.hpp"
#include "pfv/pore_flow.hpp"
#include "pfv/volume_rates.hpp"
#include "triangulation/triangulate.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace p2f;
using namespace p2f::pfv;

namespace {

particles::Packing cloud(std::int64_t n, std::uint64_t seed) {
  particles::PsdParams psd;
  psd.kind = particles::PsdKind::bidisperse;
  psd.fine_mass_ratio = 0.3;
  particles::LooseCloudParams c;
  c.n = n;
  c.seed = seed;
  return particles::make_loose_cloud(psd, c);
}

struct Mesh {
  particles::Packing packing;
  triangulation::PoreMesh mesh;
  PoreGeometry geometry;
  std::vector<ThroatShares> shares;
  explicit Mesh(particles::Packing p) : packing(std::move(p)) {
    mesh = triangulation::triangulate(packing);
    geometry = compute_pore_geometry(mesh, packing.spheres, FlowParams{}, &shares);
  }
};

/// Sum of the sphere forces plus the wall loads along their outward normals: what the fluid
/// exerts on everything that bounds it.
Vec3 total_force(const std::vector<Vec3>& f, const std::array<Real, n_walls>& walls) {
  Vec3 sum = Vec3::Zero();
  for (const Vec3& x : f) sum += x;
  for (int w = 0; w < n_walls; ++w) sum[wall_axis(w)] += wall_sign(w) * walls[static_cast<std::size_t>(w)];
  return sum;
}

linalg::SolverParams direct() {
  linalg::SolverParams s;
  s.kind = linalg::SolverKind::cholmod;
  s.relative_tolerance = 1e-14;  // the mass balance is the sum of the flow rows' residuals
  return s;
}

}  // namespace

TEST_CASE("fluid forces: a uniform pressure gives zero force on every sphere and p x area on each wall",
          "[pfv][forces]") {
  const Mesh m(cloud(300, 3));
  const FluidForceOperator op = build_force_operator(m.mesh, m.geometry, m.shares, m.packing.spheres.n());
  const std::vector<Real> p(m.mesh.n_cells(), 1e5);
  std::vector<Vec3> f;
  std::array<Real, n_walls> walls{};
  apply_force_operator(op, p, f, walls);
  REQUIRE(f.size() == m.packing.spheres.n());
  for (const Vec3& x : f) REQUIRE(x.norm() == 0.0);  // only pressure differences enter
  // The footprints of the boundary cells tile each wall (closure of the cells): round-off.
  const Vec3 size = m.packing.box.size();
  for (int w = 0; w < n_walls; ++w) {
    const int a = wall_axis(w);
    const Real area = size[(a + 1) % 3] * size[(a + 2) % 3];
    CHECK(walls[static_cast<std::size_t>(w)] == Approx(1e5 * area).epsilon(1e-12));
  }
}

TEST_CASE("fluid forces: in a steady permeameter the grains and walls carry dp x S", "[pfv][forces]") {
  const Mesh m(cloud(400, 5));
  const FluidForceOperator op = build_force_operator(m.mesh, m.geometry, m.shares, m.packing.spheres.n());
  const Vec3 size = m.packing.box.size();
  for (int axis = 0; axis < 3; ++axis) {
    PoreFlow flow(m.mesh, m.geometry, direct());
    const Real dp = 2000.0;
    const FlowSolution s = flow.solve(permeameter_conditions(axis, dp));
    std::vector<Vec3> f;
    std::array<Real, n_walls> walls{};
    apply_force_operator(op, s.cell_pressure, f, walls);
    Vec3 grains = Vec3::Zero();
    for (const Vec3& x : f) grains += x;
    const Real section = size[(axis + 1) % 3] * size[(axis + 2) % 3];
    // Grains plus lateral walls balance dp S along the axis; the in and out faces carry
    // p_in S and p_out S; the whole closes to round-off (issue: 1e-8 relative).
    CHECK(std::abs(grains[axis] - dp * section) <= 1e-8 * dp * section);
    CHECK(total_force(f, walls).norm() <= 1e-12 * (1e5 + dp) * section);
    CHECK(walls[static_cast<std::size_t>(2 * axis)] == Approx(dp * section).epsilon(1e-12));
    CHECK(std::abs(walls[static_cast<std::size_t>(2 * axis + 1)]) <= 1e-12 * dp * section);
    // The grains are pushed downstream: the drag is the dominant part of the force.
    CHECK(grains[axis] > 0);
  }
}

TEST_CASE("fluid forces: any pressure field closes on grains + walls; the pressure part alone does not",
          "[pfv][forces]") {
  const Mesh m(cloud(300, 7));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<Real> u(-1e3, 1e3);
  std::vector<Real> p(m.mesh.n_cells());
  for (Real& x : p) x = u(rng);
  std::vector<Vec3> f;
  std::array<Real, n_walls> walls{};
  const Real scale = 1e3 * m.packing.box.size().prod() / m.packing.box.size().minCoeff();
  apply_force_operator(build_force_operator(m.mesh, m.geometry, m.shares, m.packing.spheres.n()), p, f, walls);
  CHECK(total_force(f, walls).norm() <= 1e-12 * scale);
  FluidForceParams pressure_only;
  pressure_only.viscous = false;
  apply_force_operator(build_force_operator(m.mesh, m.geometry, m.shares, m.packing.spheres.n(), pressure_only), p,
                       f, walls);
  CHECK(total_force(f, walls).norm() > 1e-6 * scale);
}

TEST_CASE("volume rates: exact derivatives of the cell volumes, summing to the box's rate", "[pfv][volume]") {
  const Mesh m(cloud(300, 3));
  const VolumeRateOperator op = build_volume_rates(m.mesh, m.packing.spheres);
  const std::size_t n = m.packing.spheres.n();
  std::mt19937_64 rng(4);
  std::normal_distribution<Real> g(0.0, 1.0);
  std::vector<Vec3> v(n);
  for (Vec3& x : v) x = Vec3(g(rng), g(rng), g(rng));
  std::array<Real, n_walls> wv{};
  for (Real& x : wv) x = g(rng);
  std::vector<Real> rate;
  cell_volume_rates(m.mesh, op, v, wv, rate);
  // Central differences of the volumes of the same cells (connectivity kept) with the spheres
  // moved by +-h v and the walls by +-h wv: the volumes are cubic in the coordinates, so the
  // error is O(h^2) ~ 1e-10 relative for h = 1e-5 of the box.
  const Real h = 1e-5 * m.packing.box.size().minCoeff();
  auto volumes = [&](Real s) {
    particles::ParticleSet sp = m.packing.spheres;
    for (std::size_t i = 0; i < n; ++i) sp.position[i] += s * v[i];
    triangulation::PoreMesh moved = m.mesh;
    for (int w = 0; w < n_walls; ++w) {
      Real& c = wall_is_max(w) ? moved.box.hi[wall_axis(w)] : moved.box.lo[wall_axis(w)];
      c += wall_sign(w) * s * wv[static_cast<std::size_t>(w)];
    }
    return compute_pore_geometry(moved, sp, FlowParams{}).volume;
  };
  const std::vector<Real> plus = volumes(h), minus = volumes(-h);
  Real worst = 0, total = 0;
  const Real typical = m.packing.box.size().prod() / static_cast<Real>(m.mesh.n_cells()) / h * h;
  for (std::size_t k = 0; k < m.mesh.n_cells(); ++k) {
    const Real fd = (plus[k] - minus[k]) / (2 * h);
    worst = std::max(worst, std::abs(fd - rate[k]));
    total += rate[k];
  }
  INFO("largest difference " << worst);
  CHECK(worst <= 1e-6 * typical / h);
  // Sum: only the walls change the box volume.
  const Vec3 size = m.packing.box.size();
  Real box_rate = 0;
  for (int w = 0; w < n_walls; ++w) {
    const int a = wall_axis(w);
    box_rate += size[(a + 1) % 3] * size[(a + 2) % 3] * wv[static_cast<std::size_t>(w)];
  }
  CHECK(total == Approx(box_rate).epsilon(1e-10).margin(1e-12 * size.prod()));
  std::array<Real, n_walls> still{};
  cell_volume_rates(m.mesh, op, v, still, rate);
  Real sum = 0, magnitude = 0;
  for (Real r : rate) {
    sum += r;
    magnitude += std::abs(r);
  }
  CHECK(std::abs(sum) <= 1e-12 * magnitude);
}

TEST_CASE("pore flow: transient solves keep the mass balance, reuse the factorisation", "[pfv][transient]") {
  const Mesh m(cloud(400, 13));
  const VolumeRateOperator op = build_volume_rates(m.mesh, m.packing.spheres);
  std::mt19937_64 rng(8);
  std::normal_distribution<Real> g(0.0, 1e-3);
  std::vector<Vec3> v(m.packing.spheres.n());
  for (Vec3& x : v) x = Vec3(g(rng), g(rng), g(rng));
  std::array<Real, n_walls> wv{};
  wv[z_max] = -1e-3;
  std::vector<Real> rate;
  cell_volume_rates(m.mesh, op, v, wv, rate);
  BoundaryConditions drained_top{};
  drained_top[z_max] = {true, 0.0};
  PoreFlow flow(m.mesh, m.geometry, direct());
  TransientTerms terms;
  terms.volume_rate = rate;
  const FlowSolution a = flow.solve(drained_top, terms);
  CHECK(a.refactorised);
  CHECK(a.mass_balance_error < 1e-12);
  CHECK(a.net_inflow == Approx(a.volume_rate).epsilon(1e-10));
  // The piston squeezes the sample: fluid leaves through the top, the pressure is positive.
  CHECK(a.net_inflow < 0);
  const FlowSolution b = flow.solve(drained_top, terms);
  CHECK_FALSE(b.refactorised);
  CHECK(b.cell_pressure == a.cell_pressure);
  // Compressible, fully closed: the fluid stores what the pores lose. (The storage diagonal
  // beta / dt = V_void / (K_f dt) must not be negligible against the conductances, ~1e-8 m^3/(Pa s)
  // here: a closed cell of water over a DEM step is ~1e-7 of them, and no solver resolves the
  // pressure differences of such a system; it is then reported as a solver failure.)
  TransientTerms closed;
  closed.volume_rate = rate;
  closed.bulk_modulus = 1e3;
  closed.dt = 1.0;
  std::vector<Real> p0(m.mesh.n_cells(), 100.0);
  closed.previous_pressure = p0;
  const FlowSolution c = flow.solve(BoundaryConditions{}, closed);
  INFO(c.solver.summary());
  CHECK(c.refactorised);
  CHECK(c.net_inflow == 0.0);
  // Closed, the pressure is set by the storage alone (~1e-4 of the conductances here): the
  // system's condition number is ~1e8 and a backward-stable solve balances the mass to
  // ~eps x 1e8, not to eps (measured 9e-10).
  CHECK(c.storage_rate == Approx(-c.volume_rate).epsilon(1e-6));
  CHECK(c.mass_balance_error < 1e-8);
  CHECK(c.n_isolated_cells == 0);
  // Incompressible and closed: refused, not a NaN field.
  CHECK_THROWS_AS(flow.solve(BoundaryConditions{}, terms), RunError);
}
