// A compressible fluid in a sealed box whose top wall moves in: every face closed, so the
// volume the walls sweep out is all taken by compressing the fluid, and the pore pressure follows
// p = K_f dV / V_void (small strains, the pressure uniform). The storage term of each solve spans
// the steps since the previous one, so the pressure does not depend on the solve interval.
#include "dem/engine.hpp"
#include "particles/loose_cloud.hpp"
#include "sim/coupled_flow.hpp"

#include <catch2/catch.hpp>

#include <numeric>

using namespace p2f;

namespace {

struct Outcome {
  Real mean_pressure;  ///< Void-volume weighted [Pa].
  Real expected;       ///< K_f x swept volume / void volume [Pa].
  std::int64_t solves;
};

Outcome compress(std::int64_t solve_interval, std::int64_t steps) {
  particles::PsdParams psd;  // 1 mm beads
  particles::LooseCloudParams cloud;
  cloud.n = 300;
  cloud.seed = 5;
  const particles::Packing p = particles::make_loose_cloud(psd, cloud);
  dem::DemParams dp;
  dp.threads = 1;
  dem::WallParams walls;
  constexpr Real v = 1e-3;  // the top wall moves in at 1 mm/s
  walls.faces[z_max].mode = dem::WallMode::velocity;
  walls.faces[z_max].velocity = -v;
  dem::DemEngine e(p.spheres, p.box, {}, dp, walls);
  pfv::FlowParams fp;
  sim::CouplingParams cp;
  cp.bulk_modulus = 1e5;  // a gassy liquid: a measurable pressure in a few hundred steps
  cp.solve_interval = solve_interval;
  cp.remesh_displacement = 10;  // one mesh: the void volume is the mesh's
  sim::CoupledFlow flow(fp, cp, {});
  flow.set_conditions(pfv::BoundaryConditions{});  // sealed: no face drained
  const Real area = e.walls().box.size().x() * e.walls().box.size().y();
  const Real z0 = e.walls().box.hi.z();
  for (std::int64_t s = 0; s < steps; ++s) {
    flow.before_step(e);
    REQUIRE(e.step().ok());
  }
  flow.final_update(e);  // solves at the last step
  const std::vector<Real>& vv = flow.geometry().void_volume;
  const std::vector<Real>& pc = flow.solution().cell_pressure;
  Real pv = 0, vol = 0;
  for (std::size_t k = 0; k < vv.size(); ++k) {
    pv += pc[k] * vv[k];
    vol += vv[k];
  }
  const Real swept = area * (z0 - e.walls().box.hi.z());
  return {pv / vol, cp.bulk_modulus * swept / vol, flow.times().solves};
}

}  // namespace

TEST_CASE("compressible fluid, sealed: p = K_f dV / V, whatever the solve interval", "[sim][coupling]") {
  const std::int64_t steps = 600;
  const Outcome every = compress(1, steps);
  const Outcome fifth = compress(5, steps);
  INFO("k = 1: " << every.mean_pressure << " Pa (" << every.solves << " solves), k = 5: " << fifth.mean_pressure
                 << " Pa (" << fifth.solves << " solves), K_f dV / V = " << every.expected << " Pa");
  REQUIRE(every.expected > 10.0);
  REQUIRE(fifth.solves < every.solves / 4);
  // The wall sweeps the volume (the spheres barely move in 600 steps); the rest of the
  // difference is the volume the moving spheres and the mesh's fixed geometry do not follow:
  // a few per cent.
  CHECK(every.mean_pressure == Approx(every.expected).epsilon(0.05));
  // Solving every 5 steps integrates the same storage: within 1 % of solving every step (with
  // one step as dt in the storage term it came out 5 times smaller).
  CHECK(fifth.mean_pressure == Approx(every.mean_pressure).epsilon(0.01));
}
