// Stage `permeameter`: steady permeability of the current sample (pfv/permeability.hpp).
#include "pfv/permeability.hpp"
#include "sim/stages/context.hpp"

#include <fmt/format.h>

namespace p2f::sim::stage {

StageReport permeameter(Context& c) {
  const RunSettings& in = c.settings;
  const pfv::PermeabilityReport r =
      pfv::measure_permeability(c.sample.current(), in.flow, in.permeameter, in.linear_solver);
  static constexpr const char* axis_name[3] = {"x", "y", "z"};
  std::string text = fmt::format("  {:<24} porosity {:.4f}, D* {:.4g} m, {} cells, {} pores\n", "sample",
                                 r.measures.porosity, r.measures.d_star, r.n_cells, r.n_pores);
  for (const pfv::AxisPermeability& a : r.axes)
    text += fmt::format("  {:<24} K = {:.4g} m^2, K* = {:.4g}, k = {:.4g} m/s, mass balance {:.2g}\n",
                        fmt::format("permeability ({})", axis_name[a.axis]), a.K, a.K_star, a.hydraulic_conductivity,
                        a.mass_balance);
  for (const pfv::Estimate& est : r.estimates)
    text += fmt::format("  {:<24} K = {:.4g} m^2, K* = {:.4g}\n", est.name, est.K, est.K_star);
  return {c.stage.name, text, {}};
}

}  // namespace p2f::sim::stage
