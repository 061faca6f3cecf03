// The automatic solve interval (coupling.solve_interval = 0): at each remesh the largest k <= 20
// with lambda k dt <= 0.05, so that the drag relaxes the velocities by at most 5 % between two
// solves; the engine's step is then bounded with the drag rate x k.
#include "dem/engine.hpp"
#include "particles/loose_cloud.hpp"
#include "sim/coupled_flow.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace p2f;

namespace {

struct Choice {
  std::int64_t k;
  Real lambda, dt_free, engine_drag;
};

/// 400 loose beads of 1 mm.
particles::Packing loose() {
  particles::PsdParams psd;
  particles::LooseCloudParams cloud;
  cloud.n = 400;
  cloud.seed = 8;
  return particles::make_loose_cloud(psd, cloud);
}

Choice automatic(Real viscosity) {
  const particles::Packing p = loose();
  dem::DemParams dp;
  dp.threads = 1;
  dem::DemEngine e(p.spheres, p.box, {}, dp);
  const Real dt_free = dp.time_step_safety * e.stable_time_step();  // no drag declared yet
  pfv::FlowParams fp;
  fp.viscosity = viscosity;
  sim::CoupledFlow flow(fp, {}, {});
  pfv::BoundaryConditions bc{};
  bc[z_max] = {true, 0.0};
  flow.set_conditions(bc);
  flow.before_step(e);
  return {flow.solve_interval(), flow.drag_rate(), dt_free, e.drag_rate()};
}

}  // namespace

TEST_CASE("solve interval: automatic, from the drag rate and the drag-free step", "[sim][coupling]") {
  const Choice water = automatic(1e-3);
  INFO("water: k " << water.k << ", lambda dt " << water.lambda * water.dt_free);
  CHECK(water.k > 1);
  CHECK(water.k <= sim::CouplingParams::max_auto_solve_interval);
  CHECK(water.lambda * water.k * water.dt_free <= sim::CouplingParams::auto_drag_per_solve);
  if (water.k < sim::CouplingParams::max_auto_solve_interval)  // the largest such k
    CHECK(water.lambda * (water.k + 1) * water.dt_free > sim::CouplingParams::auto_drag_per_solve);
  CHECK(water.engine_drag == Approx(water.lambda * water.k).epsilon(1e-15));
  const Choice viscous = automatic(0.5);
  INFO("0.5 Pa s: lambda dt " << viscous.lambda * viscous.dt_free);
  CHECK(viscous.lambda * viscous.dt_free > sim::CouplingParams::auto_drag_per_solve);
  CHECK(viscous.k == 1);
  CHECK(viscous.engine_drag == Approx(viscous.lambda).epsilon(1e-15));
}

TEST_CASE("coupled step: a fixed step above the coupled stable step is refused with both numbers",
          "[sim][coupling]") {
  const particles::Packing p = loose();
  dem::DemParams dp;
  dp.threads = 1;
  dem::DemEngine probe(p.spheres, p.box, {}, dp);
  // Stable for the contacts alone (the dry run would take it), not with a viscous fluid's drag
  // (5 Pa s: zeta ~ 1; at 0.5 Pa s these loose beads keep 0.9 of the contact step).
  dp.time_step = 0.9 * probe.critical_time_step();
  dem::DemEngine e(p.spheres, p.box, {}, dp);
  pfv::FlowParams fp;
  fp.viscosity = 5.0;
  sim::CouplingParams cp;
  cp.solve_interval = 1;
  sim::CoupledFlow flow(fp, cp, {});
  pfv::BoundaryConditions bc{};
  bc[z_max] = {true, 0.0};
  flow.set_conditions(bc);
  try {
    flow.before_step(e);
    FAIL("dem.time_step above the coupled stable step was accepted");
  } catch (const RunError& err) {
    const std::string m = err.what();
    CHECK_THAT(m, Catch::Contains("exceeds the coupled stable step"));
    CHECK_THAT(m, Catch::Contains("dem.time_step"));
    CHECK_THAT(m, Catch::Contains("drag rate"));
  }
  // The same step in water is accepted (its drag is weak).
  fp.viscosity = 1e-3;
  sim::CoupledFlow water(fp, cp, {});
  water.set_conditions(bc);
  dem::DemEngine w(p.spheres, p.box, {}, dp);
  CHECK_NOTHROW(water.before_step(w));
}

TEST_CASE("coupled step: the stable step keeps the contacts' margin on the drag's limit", "[sim][coupling]") {
  // stable_time_step() = L / sqrt(2), L the leapfrog limit (2 / omega)(sqrt(1 + zeta^2) - zeta)
  // at the Gershgorin bound omega = sqrt(2) / critical: critical without drag, sqrt(2) / lambda
  // (1 / sqrt(2) of the drag's own limit 2 / lambda) when the drag dominates.
  const particles::Packing p = loose();
  dem::DemParams dp;
  dp.threads = 1;
  dem::DemEngine e(p.spheres, p.box, {}, dp);
  const Real critical = e.critical_time_step();
  CHECK(e.stable_time_step() == critical);
  for (const Real lambda_critical : {0.1, 1.0, 10.0, 1e4}) {
    const Real lambda = lambda_critical / critical;
    e.set_drag_rate(lambda);
    const Real omega = std::numbers::sqrt2 / critical, zeta = lambda / (2 * omega);
    const Real limit = (2 / omega) * (std::sqrt(1 + zeta * zeta) - zeta);
    INFO("lambda critical = " << lambda_critical);
    CHECK(e.stable_time_step() == Approx(limit / std::numbers::sqrt2).epsilon(1e-12));
    CHECK(e.time_step() == Approx(dp.time_step_safety * e.stable_time_step()).epsilon(1e-15));
  }
  CHECK(e.stable_time_step() * 1e4 / critical == Approx(std::numbers::sqrt2).epsilon(1e-3));
}

TEST_CASE("dem: the stable step is a function of the critical step and the drag rate alone", "[dem]") {
  using p2f::dem::stable_time_step;
  CHECK(stable_time_step(2e-6, 0.0) == 2e-6);  // no drag: the critical step itself, exactly
  // lambda critical = 2 sqrt(2) (zeta = 1): sqrt(2) - 1 of the critical step.
  CHECK(stable_time_step(1e-5, 2.0 * std::numbers::sqrt2 / 1e-5) == Approx(1e-5 * (std::numbers::sqrt2 - 1)).epsilon(1e-14));
  // A strong drag (zeta >> 1): sqrt(1 + zeta^2) - zeta -> 1 / (2 zeta), the step -> sqrt(2) / lambda.
  CHECK(stable_time_step(1e-5, 1e9) == Approx(std::numbers::sqrt2 / 1e9).epsilon(1e-6));
  // Monotone in the drag.
  CHECK(stable_time_step(1e-5, 1e4) > stable_time_step(1e-5, 1e5));
}
