#include "lbm/permeability.hpp"

#include "core/error.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <algorithm>
#include <cmath>
#include <memory>

namespace p2f::lbm {

LbmPermeabilityReport measure_permeability_lbm(const particles::Packing& packing, const pfv::FlowParams& flow,
                                               const pfv::PermeameterParams& permeameter, const LbmOptions& o,
                                               Progress* progress) {
  permeameter.validate();
  LbmPermeabilityReport r;
  Stopwatch clock;
  r.measures = pfv::measure_packing(packing);
  r.estimates = pfv::empirical_estimates(r.measures);
  r.grid = make_grid(packing, o.resolution, o.max_nodes);
  voxelise(packing, {o.periodic, o.periodic, o.periodic}, r.grid);
  r.lattice_porosity = r.grid.porosity();
  r.resolution = 2 * *std::min_element(packing.spheres.radius.begin(), packing.spheres.radius.end()) / r.grid.h;
  r.box_mismatch = r.grid.box_mismatch(packing.box);
  r.times.add("voxelise", clock.seconds());
  std::int64_t done = 1;
  if (progress) progress->update(done);
  const Vec3 L = packing.box.size();
  for (int axis : permeameter.axes) {
    clock.restart();
    StokesParams p;
    p.axis = axis;
    for (int a = 0; a < 3; ++a) {
      if (o.periodic) p.faces[a] = Face::periodic;
      else if (a == axis) p.faces[a] = Face::flow;
      else p.faces[a] = o.walls == Walls::slip ? Face::slip : Face::no_slip;
    }
    p.tau = o.tau;
    p.tolerance = o.tolerance;
    p.balance_tolerance = o.balance_tolerance;
    p.max_iterations = o.max_iterations;
    p.keep_fields = o.keep_fields;
    // Every check in the debug log; every 10 s in the ordinary log (a solve takes minutes).
    auto last_line = std::make_shared<Stopwatch>();
    p.on_check = [axis, last_line, tol = o.tolerance](std::int64_t iterations, Real, Real change, Real balance) {
      constexpr const char* name[3] = {"x", "y", "z"};
      const bool show = last_line->seconds() > 10.0;
      if (show) last_line->restart();
      spdlog::log(show ? spdlog::level::info : spdlog::level::debug,
                  "lbm: axis {}: iteration {}: relative change of the flux {:.2e} (stops below {:.0e}), flux "
                  "balance {:.2e}", name[axis], iterations, change, tol, balance);
    };
    LbmAxis x;
    x.axis = axis;
    // Closed pockets carry no flux: solid for this axis (the reported lattice porosity keeps them).
    VoxelGrid grid = r.grid;
    x.dead_nodes = fill_dead_pockets(grid, axis, {o.periodic, o.periodic, o.periodic});
    x.solve = solve_stokes(grid, p);
    const Real h = r.grid.h;
    x.K = x.solve.K * h * h;
    x.K_star = r.measures.d_star > 0 ? x.K / (r.measures.d_star * r.measures.d_star) : 0;
    x.hydraulic_conductivity = x.K * permeameter.fluid_density * permeameter.gravity / flow.viscosity;
    const Real area = L[(axis + 1) % 3] * L[(axis + 2) % 3];
    const Real Q = x.K * area * permeameter.pressure_drop / (flow.viscosity * L[axis]);
    const Real U = x.solve.superficial_velocity;
    x.inflow = U != 0 ? Q * x.solve.flux_in / U : 0;
    x.outflow = U != 0 ? -Q * x.solve.flux_out / U : 0;
    if (o.keep_fields && !x.solve.velocity.empty()) {
      // Stokes flow is linear: lattice fields scale to the physical pressure gradient g = dp / L.
      const Real g = permeameter.pressure_drop / L[axis];
      const Real velocity_scale = g * h * h / flow.viscosity * x.solve.viscosity / p.force;
      const Real pressure_scale = g * h / p.force;
      x.velocity.resize(x.solve.velocity.size());
      for (std::size_t k = 0; k < x.velocity.size(); ++k) x.velocity[k] = x.solve.velocity[k] * velocity_scale;
      x.pressure.resize(x.solve.pressure.size());
      const auto& n = r.grid.n;
      for (std::int64_t k = 0; k < n[2]; ++k)
        for (std::int64_t j = 0; j < n[1]; ++j)
          for (std::int64_t i = 0; i < n[0]; ++i) {
            const std::int64_t ijk[3] = {i, j, k};
            const auto idx = static_cast<std::size_t>(r.grid.index(i, j, k));
            if (r.grid.solid[idx]) continue;
            const Real s = (static_cast<Real>(ijk[axis]) + 0.5) * h;
            const Real length = static_cast<Real>(n[axis]) * h;
            x.pressure[idx] = (o.periodic ? 0.0 : permeameter.pressure_drop * (1 - s / length)) +
                              x.solve.pressure[idx] * pressure_scale;
          }
      x.solve.velocity.clear();
      x.solve.pressure.clear();
    }
    r.axes.push_back(std::move(x));
    r.times.add("lattice", clock.seconds());
    if (progress) progress->update(++done);
  }
  return r;
}

}  // namespace p2f::lbm
