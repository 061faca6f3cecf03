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

#include <cmath>
#include <iostream>

using namespace p2f;

namespace {

struct Sample {
  particles::Packing packing;
  particles::Material material;
  dem::DemParams dem;
};

Sample packed_column(std::int64_t n) {
  particles::PsdParams psd;  // monodisperse 1 mm
  particles::LooseCloudParams cloud;
  cloud.n = n;
  cloud.seed = 21;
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

}  // namespace

TEST_CASE("consolidation: settlement and pore pressures follow Terzaghi within 10 %", "[sim][terzaghi][slow]") {
  const Sample s = packed_column(1000);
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
  const Real settlement_error = errors.settlement, pressure_error = errors.pressure;
  std::cout << fmt::format("terzaghi: H {:.4g} m, M {:.4g} Pa, K {:.4g} m^2, c_v {:.4g} m^2/s, duration {:.4g} s, "
                           "{} coupled steps, dt {:.3g} s, drag rate {:.3g} 1/s, {} remeshes; settlement error "
                           "{:.3f}, pressure error {:.3f}, mass balance {:.2g}\n",
                           height, modulus, K, terzaghi.consolidation_coefficient, cp.duration,
                           coupled.times().steps, wet.time_step(), coupled.drag_rate(), coupled.times().remeshes,
                           settlement_error, pressure_error, r.worst_mass_balance);
  CHECK(settlement_error < 0.10);
  CHECK(pressure_error < 0.10);
  CHECK(r.worst_mass_balance < 1e-8);
}
