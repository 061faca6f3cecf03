#include "core/error.hpp"
#include "particles/loose_cloud.hpp"
#include "pfv/permeability.hpp"
#include "triangulation/triangulate.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace p2f;
using namespace p2f::pfv;

namespace {

particles::Packing bidisperse_cloud(std::int64_t n, std::uint64_t seed, Vec3 aspect = Vec3::Ones()) {
  particles::PsdParams psd;
  psd.kind = particles::PsdKind::bidisperse;
  psd.fine_mass_ratio = 0.3;
  particles::LooseCloudParams c;
  c.n = n;
  c.seed = seed;
  c.aspect = aspect;
  return particles::make_loose_cloud(psd, c);
}

/// Permeabilities along `axes` of a packing, all from one mesh and one solver pattern.
std::vector<AxisPermeability> permeabilities(const particles::Packing& p, const FlowParams& flow,
                                             PermeameterParams perm, linalg::SolverKind kind,
                                             std::vector<int> axes = {0, 1, 2}) {
  const auto mesh = triangulation::triangulate(p);
  const auto geometry = compute_pore_geometry(mesh, p.spheres, flow);
  linalg::SolverParams sp;
  sp.kind = kind;
  // The mass imbalance is the sum of the residuals of the flow rows; CHOLMOD reaches
  // round-off, AMG-CG needs a residual of ~1e-13 to keep the imbalance below 1e-10.
  sp.relative_tolerance = 1e-13;
  PoreFlow steady(mesh, geometry, sp);
  const PackingMeasures m = measure_packing(p);
  std::vector<AxisPermeability> out;
  for (int a : axes)
    out.push_back(permeability_from_flow(steady.solve(permeameter_conditions(a, perm.pressure_drop)), a,
                                         p.box, flow, perm, m));
  return out;
}

particles::Packing scaled(particles::Packing p, double s) {
  p.box.lo *= s;
  p.box.hi *= s;
  for (std::size_t i = 0; i < p.spheres.n(); ++i) {
    p.spheres.position[i] *= s;
    p.spheres.radius[i] *= s;
  }
  return p;
}

}  // namespace

TEST_CASE("pfv: flux in equals flux out on random packings, with both solvers", "[pfv]") {
  for (auto kind : {linalg::SolverKind::cholmod, linalg::SolverKind::amg_cg}) {
    for (std::uint64_t seed : {1u, 2u}) {
      const auto p = bidisperse_cloud(700, seed);
      for (const auto& r : permeabilities(p, {}, {}, kind)) {
        CHECK(r.inflow > 0);
        CHECK(r.outflow < 0);
        // Steady incompressible flow: the only imbalance is the solver's residual (1e-10 target,
        // CHOLMOD reaches round-off, AMG-CG the requested tolerance).
        CHECK(r.mass_balance < 1e-10);
        CHECK(std::isfinite(r.K));
        CHECK(r.K > 0);
        CHECK(r.flow.n_isolated_cells == 0);
      }
    }
  }
}

TEST_CASE("pfv: both solvers give the same permeability", "[pfv]") {
  const auto p = bidisperse_cloud(700, 5);
  const auto direct = permeabilities(p, {}, {}, linalg::SolverKind::cholmod);
  const auto amg = permeabilities(p, {}, {}, linalg::SolverKind::amg_cg);
  for (int a = 0; a < 3; ++a) CHECK(amg[a].K == Approx(direct[a].K).epsilon(1e-8));
}

TEST_CASE("pfv: K is independent of dp and of the viscosity while Q scales as dp / mu",
          "[pfv]") {
  // K = mu Q L / (S dp): Q is proportional to dp / mu, so K depends on neither.
  // Tolerance 1e-10: another mu rescales every conductance with a rounding of its own, so the
  // two systems differ by eps per entry and their solutions by up to kappa eps (kappa ~1e4-1e5
  // for conductances over three decades); measured 7e-13 (x86-64 baseline) and 1.9e-12
  // (-march=native, FMA). A K that depended on dp or mu at all would be off by far more.
  const auto p = bidisperse_cloud(500, 3);
  PermeameterParams a, b;
  b.pressure_drop = 1234.5;
  FlowParams water, oil;
  oil.viscosity = 0.37;
  const double K0 = permeabilities(p, water, a, linalg::SolverKind::cholmod, {2})[0].K;
  const auto r_dp = permeabilities(p, water, b, linalg::SolverKind::cholmod, {2})[0];
  const auto r_mu = permeabilities(p, oil, a, linalg::SolverKind::cholmod, {2})[0];
  CHECK(r_dp.K == Approx(K0).epsilon(1e-10));
  CHECK(r_mu.K == Approx(K0).epsilon(1e-10));
  // The flow rate itself scales as dp / mu.
  const double Q0 = permeabilities(p, water, a, linalg::SolverKind::cholmod, {2})[0].inflow;
  CHECK(r_dp.inflow == Approx(Q0 * 1234.5).epsilon(1e-10));
  CHECK(r_mu.inflow == Approx(Q0 * 1e-3 / 0.37).epsilon(1e-10));
  // The hydraulic conductivity k = K rho g / mu is inversely proportional to mu.
  CHECK(r_mu.hydraulic_conductivity == Approx(K0 * 1000 * 9.81 / 0.37).epsilon(1e-10));
}

TEST_CASE("pfv: a homothety by 10 multiplies K by 100 and leaves K* unchanged", "[pfv]") {
  const auto p = bidisperse_cloud(500, 4);
  const auto r1 = permeabilities(p, {}, {}, linalg::SolverKind::cholmod, {0, 2});
  const auto r10 = permeabilities(scaled(p, 10.0), {}, {}, linalg::SolverKind::cholmod, {0, 2});
  for (int a = 0; a < 2; ++a) {
    CHECK(r10[a].K == Approx(100 * r1[a].K).epsilon(1e-9));
    CHECK(r10[a].K_star == Approx(r1[a].K_star).epsilon(1e-9));
  }
}

TEST_CASE("pfv: permuting the axes of a packing permutes its permeabilities", "[pfv]") {
  const auto p = bidisperse_cloud(600, 6, Vec3(1.0, 1.3, 0.8));
  particles::Packing q = p;  // (x, y, z) -> (y, z, x)
  auto rotate = [](const Vec3& v) { return Vec3(v.y(), v.z(), v.x()); };
  q.box.lo = rotate(p.box.lo);
  q.box.hi = rotate(p.box.hi);
  for (std::size_t i = 0; i < p.spheres.n(); ++i) q.spheres.position[i] = rotate(p.spheres.position[i]);
  const auto rp = permeabilities(p, {}, {}, linalg::SolverKind::cholmod);
  const auto rq = permeabilities(q, {}, {}, linalg::SolverKind::cholmod);
  // New axis 0 is old axis 1, 1 is 2, 2 is 0; the triangulation is unique for points in
  // general position, so only round-off differs.
  CHECK(rq[0].K == Approx(rp[1].K).epsilon(1e-9));
  CHECK(rq[1].K == Approx(rp[2].K).epsilon(1e-9));
  CHECK(rq[2].K == Approx(rp[0].K).epsilon(1e-9));
}

TEST_CASE("pfv: empirical estimates follow eq. 8-10 and Kozeny-Carman gives K* = n/5", "[pfv]") {
  PackingMeasures m;
  m.porosity = 0.4;
  m.d10 = 1e-3;
  m.specific_surface = 6000.0;  // d = 1 mm
  m.sauter_diameter = 1e-3;
  m.d_star = m.porosity / (m.specific_surface * (1 - m.porosity));
  const auto e = empirical_estimates(m);
  REQUIRE(e.size() == 4);
  CHECK(e[0].K == Approx(0.01 * std::pow(0.4, 3.287) * 1e-6));
  CHECK(e[1].K == Approx(8.4e-3 * std::pow(0.27 / std::cbrt(0.6), 2) * 1e-6));
  CHECK(e[2].K_star == Approx(0.4 / 5));
  // Kozeny-Carman (180 form) and van der Hoef agree within 3 % for solid fractions 0.5-0.64.
  CHECK(e[3].K == Approx(e[2].K).epsilon(0.03));
}
