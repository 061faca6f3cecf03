// coupling.threads = 2: the contact forces run beside the fluid solve, whose sweeps and force
// operator split into tasks of the same team. Each array has one writer and the sums keep their
// order, so a run is the same to the last bit as with one thread.
#include "dem/engine.hpp"
#include "packing/packer.hpp"
#include "particles/loose_cloud.hpp"
#include "sim/coupled_flow.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace p2f;

namespace {

struct Outcome {
  std::vector<Vec3> position, velocity;
  std::vector<Real> pressure;
  std::size_t contacts = 0;
  std::int64_t solves = 0;
};

Outcome load_step(const particles::Packing& packed, int threads) {
  dem::DemParams dp;
  dp.threads = 1;
  dem::WallParams walls;
  walls.faces[z_max].mode = dem::WallMode::stress;
  walls.faces[z_max].target_stress = 2e4;  // a load step: the grains move, the fluid is squeezed out
  dem::DemEngine e(packed.spheres, packed.box, {}, dp, walls);
  pfv::FlowParams fp;
  fp.viscosity = 0.5;
  sim::CouplingParams cp;
  cp.threads = threads;
  cp.solve_interval = 1;
  sim::CoupledFlow flow(fp, cp, {});
  pfv::BoundaryConditions bc{};
  bc[z_max] = {true, 0.0};
  flow.set_conditions(bc);
  for (int step = 0; step < 400; ++step) {
    flow.before_step(e);
    REQUIRE(e.step().ok());
  }
  flow.final_update(e);  // the pressures of the final state, no step follows
  return {e.particles().position, e.particles().velocity, flow.solution().cell_pressure, e.n_contacts(),
          flow.times().solves};
}

}  // namespace

TEST_CASE("coupled step: two threads give the same bits as one", "[sim][coupling]") {
  particles::PsdParams psd;  // monodisperse 1 mm
  particles::LooseCloudParams cloud;
  cloud.n = 500;
  cloud.seed = 5;
  dem::DemParams dp;
  dp.threads = 1;
  packing::PackParams pack;
  pack.target_porosity = 0.44;  // a small sample in a box: frictionless, it stops at ~0.425
  const packing::PackResult packed = packing::pack(particles::make_loose_cloud(psd, cloud), {}, dp, pack);
  INFO(packed.status.message);
  REQUIRE(packed.status.ok());
  const Outcome one = load_step(packed.packing, 1);
  const Outcome two = load_step(packed.packing, 2);
  REQUIRE(one.contacts > 500);  // a dense packing: the contact pass has work
  CHECK(one.solves == 401);
  CHECK(*std::max_element(one.pressure.begin(), one.pressure.end()) > 100.0);  // the load reached the fluid [Pa]
  CHECK(two.solves == one.solves);
  CHECK(two.position == one.position);
  CHECK(two.velocity == one.velocity);
  CHECK(two.pressure == one.pressure);
}
