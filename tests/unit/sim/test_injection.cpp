// Injection at a point (issue 6): a source of rate Q in the pore nearest a point of a sample at
// rest, every face drained. What goes in comes out through the faces (mass to round-off), the
// pressure peaks at the source and is nowhere negative (the PFV matrix is an M-matrix: a
// discrete maximum principle), and it follows the source when the source moves.
#include "dem/engine.hpp"
#include "particles/loose_cloud.hpp"
#include "pfv/permeability.hpp"
#include "sim/coupled_flow.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <numeric>

using namespace p2f;

namespace {

dem::DemEngine resting_sample() {
  particles::PsdParams psd;  // 1 mm beads
  particles::LooseCloudParams cloud;
  cloud.n = 500;
  cloud.porosity = 0.7;
  cloud.seed = 3;
  const particles::Packing p = particles::make_loose_cloud(psd, cloud);
  dem::DemParams dp;
  dp.threads = 1;
  return dem::DemEngine(p.spheres, p.box, {}, dp);
}

pfv::BoundaryConditions drained() {
  pfv::BoundaryConditions bc{};
  for (auto& f : bc) f = {true, 0.0};
  return bc;
}

}  // namespace

TEST_CASE("injection: a point source drains through the faces, peaks at its pore", "[sim][injection]") {
  dem::DemEngine e = resting_sample();
  sim::CoupledFlow flow({}, {}, {});
  flow.set_conditions(drained());
  const Real Q = 1e-9;  // m^3/s
  const Vec3 centre = 0.5 * (e.walls().box.lo + e.walls().box.hi);
  flow.set_sources({sim::PointSource{centre, Q}});
  flow.before_step(e);
  const pfv::FlowSolution& s = flow.solution();
  REQUIRE(flow.source_cells().size() == 1);
  const std::size_t cell = flow.source_cells()[0];
  // Nearest pore centre to the point.
  const std::vector<Vec3>& c = flow.geometry().power_centre;
  for (const Vec3& x : c) CHECK((c[cell] - centre).norm() <= (x - centre).norm());
  // Mass: the faces carry Q out (round-off of a converged direct solve with the flux sums:
  // measured 3e-14 relative, allowed 1e-12).
  const Real out = -std::accumulate(s.face_inflow.begin(), s.face_inflow.end(), 0.0);
  INFO("outflow - Q = " << out - Q);
  CHECK(out == Approx(Q).epsilon(1e-12));
  CHECK(s.mass_balance_error < 1e-12);
  CHECK(flow.source_rate() == Q);
  // Maximum principle: the peak is the source's pore, nothing below the drained faces' 0.
  const auto [lo, hi] = std::minmax_element(s.cell_pressure.begin(), s.cell_pressure.end());
  CHECK(*hi == s.cell_pressure[cell]);
  CHECK(*hi > 0);
  CHECK(*lo >= -1e-12 * *hi);
  // Every face drains some of it: each face's outflow is positive.
  for (Real q : s.face_inflow) CHECK(q < 0);
  // Further out, lower: mean pressure in shells of one bead diameter around the source.
  std::vector<Real> sum(4, 0.0), count(4, 0.0);
  for (std::size_t k = 0; k < c.size(); ++k) {
    const auto shell = static_cast<std::size_t>((c[k] - centre).norm() / 1e-3);
    if (shell < sum.size()) sum[shell] += s.cell_pressure[k], count[shell] += 1;
  }
  for (std::size_t i = 1; i < sum.size(); ++i) {
    INFO("shell " << i);
    REQUIRE(count[i] > 0);
    CHECK(sum[i] / count[i] < sum[i - 1] / count[i - 1]);
  }
  // A moved source is found again and drains the same way.
  flow.set_sources({sim::PointSource{e.walls().box.lo + 0.15 * e.walls().box.size(), Q}});
  REQUIRE(e.step().ok());  // (a second update at the same step keeps the first one's solve)
  // The step let the fluid forces move the beads; held still, the faces carry Q alone again.
  for (Vec3& v : e.particles().velocity) v = Vec3::Zero();
  flow.before_step(e);
  const pfv::FlowSolution& t = flow.solution();
  CHECK(flow.source_cells()[0] != cell);
  CHECK(-std::accumulate(t.face_inflow.begin(), t.face_inflow.end(), 0.0) == Approx(Q).epsilon(1e-12));
  CHECK(*std::max_element(t.cell_pressure.begin(), t.cell_pressure.end()) == t.cell_pressure[flow.source_cells()[0]]);
}

TEST_CASE("injection: a source with a non-finite rate is refused", "[sim][injection]") {
  sim::CoupledFlow flow({}, {}, {});
  CHECK_THROWS_AS(flow.set_sources({sim::PointSource{Vec3::Zero(), std::nan("")}}), RunError);
}

TEST_CASE("injection: a permeameter by imposed flux gives the permeameter's K", "[sim][injection]") {
  // Q into z_min, z_max drained: everything leaves through z_max, and K from Darcy with the
  // inlet's mean pressure (weighted by the footprints the flow is spread by) agrees with the
  // steady permeameter's K by imposed pressures on the same sample. Not exactly: the two
  // conditions differ at the inlet (uniform flux against uniform pressure), a boundary layer of
  // a pore or two; 10 % allowed on this 10-bead-thick sample.
  dem::DemEngine e = resting_sample();
  pfv::FlowParams fp;
  sim::CoupledFlow flow(fp, {}, {});
  pfv::BoundaryConditions bc{};
  bc[z_max] = {true, 0.0};
  flow.set_conditions(bc);
  const Real Q = 1e-9;
  std::array<Real, n_walls> in{};
  in[z_min] = Q;
  flow.set_face_flows(in);
  flow.before_step(e);
  const pfv::FlowSolution& s = flow.solution();
  CHECK(s.face_inflow[z_min] == Q);
  CHECK(-s.face_inflow[z_max] == Approx(Q).epsilon(1e-12));
  CHECK(s.mass_balance_error < 1e-12);
  Real weighted = 0, total = 0;
  for (const auto& [cell, q] : flow.face_flow_cells()) weighted += q * s.cell_pressure[cell], total += q;
  CHECK(total == Approx(Q).epsilon(1e-12));
  const Box& box = e.walls().box;
  const Real area = box.size().x() * box.size().y(), length = box.size().z();
  const Real K_flux = Q * fp.viscosity * length / (area * (weighted / total));
  particles::Packing now;
  now.box = box;
  now.spheres = e.particles();
  pfv::PermeameterParams pp;
  pp.axes = {2};
  const Real K = pfv::measure_permeability(now, fp, pp, {}).axes[0].K;
  INFO("K by flux " << K_flux << ", by pressure " << K);
  CHECK(K_flux == Approx(K).epsilon(0.10));
  // A face cannot have both.
  in[z_max] = Q;
  CHECK_THROWS_AS(flow.set_face_flows(in), RunError);
}
