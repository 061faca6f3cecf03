// Terzaghi consolidation of a packed sample in an oedometer (issue 6): the settlement curve and
// the pore-pressure profile against the analytic solution computed with the sample's own
// oedometric modulus (a dry load step of the same size) and permeability (a steady permeameter
// on the same packing).
#include "dem/measures.hpp"
#include "packing/packer.hpp"
#include "particles/loose_cloud.hpp"
#include "pfv/permeability.hpp"
#include "sim/coupled_flow.hpp"
#include "sim/oedometer.hpp"
#include "sim/terzaghi.hpp"

#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>
#include <iostream>

using namespace p2f;

namespace {

struct Sample {
  particles::Packing packing;
  particles::Material material;
  dem::DemParams dem;
};

Sample packed_column(std::int64_t n, std::uint64_t seed) {
  particles::PsdParams psd;  // monodisperse 1 mm
  particles::LooseCloudParams cloud;
  cloud.n = n;
  cloud.seed = seed;
  cloud.aspect = Vec3(1, 1, 2.5);
  Sample s;
  s.dem.threads = 1;
  packing::PackParams pack;
  pack.target_porosity = 0.42;
  const packing::PackResult r = packing::pack(particles::make_loose_cloud(psd, cloud), s.material, s.dem, pack);
  INFO(r.status.message);
  REQUIRE(r.status.ok());
  s.packing = r.packing;
  return s;
}

dem::WallParams oedometer_walls(Real top_stress) {
  dem::WallParams w;
  w.faces[z_max].mode = dem::WallMode::stress;
  w.faces[z_max].target_stress = top_stress;
  return w;
}

struct Errors {
  Real settlement = 0, pressure = 0, mass_balance = 0;
};

/// One oedometric load step of a 1 000-sphere column packed from `seed`, against Terzaghi with
/// the sample's own modulus and permeability.
Errors terzaghi_errors(std::uint64_t seed) {
  const Sample s = packed_column(1000, seed);
  const Real s0 = 10e3, ds = 10e3;
  dem::DemEngine preloaded(s.packing.spheres, s.packing.box, s.material, s.dem, oedometer_walls(s0));
  REQUIRE(sim::settle(preloaded, {}).ok());
  const Real height = preloaded.walls().box.size().z();

  // The sample's own oedometric modulus: the same load step, dry.
  dem::DemEngine dry = preloaded;
  dry.wall_params().faces[z_max].target_stress = s0 + ds;
  REQUIRE(sim::settle(dry, {}).ok());
  const Real final_settlement = preloaded.walls().box.hi.z() - dry.walls().box.hi.z();
  const Real modulus = ds * height / final_settlement;

  // Its permeability along z.
  pfv::FlowParams flow;
  flow.viscosity = 0.5;
  particles::Packing now{preloaded.walls().box, preloaded.particles(), {}, -1.0};
  pfv::PermeameterParams perm;
  const pfv::PermeabilityReport k = pfv::measure_permeability(now, flow, perm, linalg::SolverParams{});
  const Real K = k.axes[0].K;
  const sim::Terzaghi terzaghi{height, ds, K * modulus / flow.viscosity};

  // The coupled load step: top wall drained (p = 0), the other faces impermeable.
  dem::DemEngine wet = preloaded;
  wet.wall_params().faces[z_max].target_stress = s0 + ds;
  sim::CoupledFlow coupled(flow, sim::CouplingParams{}, linalg::SolverParams{});
  pfv::BoundaryConditions bc{};
  bc[z_max] = {true, 0.0};
  coupled.set_conditions(bc);
  sim::ConsolidationParams cp;
  cp.duration = 1.5 * height * height / terzaghi.consolidation_coefficient;  // T = 1.5, U = 0.99
  cp.record_interval = 50;
  const sim::ConsolidationRecord r = sim::consolidate(wet, coupled, cp);
  REQUIRE(r.status.ok());

  const sim::TerzaghiErrors errors = sim::compare_with_terzaghi(r, terzaghi, final_settlement);
  std::cout << fmt::format("terzaghi seed {}: H {:.4g} m, M {:.4g} Pa, K {:.4g} m^2, c_v {:.4g} m^2/s, duration {:.4g} s, "
                           "{} coupled steps, dt {:.3g} s, drag rate {:.3g} 1/s, {} remeshes; settlement error "
                           "{:.3f}, pressure error {:.3f}, mass balance {:.2g}\n",
                           seed, height, modulus, K, terzaghi.consolidation_coefficient, cp.duration,
                           coupled.times().steps, wet.time_step(), coupled.drag_rate(), coupled.times().remeshes,
                           errors.settlement, errors.pressure, r.worst_mass_balance);
  return {errors.settlement, errors.pressure, r.worst_mass_balance};
}

Real median3(Real a, Real b, Real c) { return std::max(std::min(a, b), std::min(std::max(a, b), c)); }

}  // namespace

// Three samples (packing seeds), not one: a single sample's error moves with the packing (it is
// the sample, not the method, that sets it; benchmarks/study "terzaghi" measures 5 seeds), and a
// round-off change of the packing trajectory must not break the test. The median holds the
// issue's 10 % bound; each sample a 15 % bound (the largest single-sample pressure error seen
// on 1 000-sphere columns, 11.3 %, with margin).
TEST_CASE("consolidation: settlement and pore pressures follow Terzaghi within 10 % (median of 3 samples)",
          "[sim][terzaghi][slow]") {
  std::vector<Errors> e;
  for (std::uint64_t seed : {21, 22, 23}) e.push_back(terzaghi_errors(seed));
  for (const Errors& x : e) {
    CHECK(x.settlement < 0.15);
    CHECK(x.pressure < 0.15);
    CHECK(x.mass_balance < 1e-8);
  }
  CHECK(median3(e[0].settlement, e[1].settlement, e[2].settlement) < 0.10);
  CHECK(median3(e[0].pressure, e[1].pressure, e[2].pressure) < 0.10);
}
