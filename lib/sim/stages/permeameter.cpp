// Stage `permeameter`: steady permeability of the current sample (pfv/permeability.hpp).
#include "pfv/permeability.hpp"
#include "sim/stages/context.hpp"

namespace p2f::sim::stage {

StageReport permeameter(Context& c) {
  const RunSettings& in = c.settings;
  const particles::Packing sample = c.sample.current();
  Progress progress("perm", 2 + static_cast<std::int64_t>(in.permeameter.axes.size()), "phases", c.progress);
  pfv::PermeabilityReport r = pfv::measure_permeability(sample, in.flow, in.permeameter, in.linear_solver, &progress);
  pfv::warn_about(sample, r);
  StageReport rep{c.stage.name, pfv::report_text(r), {}};
  rep.permeability = std::move(r);
  return rep;
}

}  // namespace p2f::sim::stage
