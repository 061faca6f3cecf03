#include "dem/dem_params.hpp"

#include "core/error.hpp"

#include <fmt/format.h>

#include <cmath>

namespace p2f::dem {

void DemParams::validate() const {
  auto value = [](Real v) { return fmt::format("{}", v); };
  if (!(time_step >= 0.0 && std::isfinite(time_step)))
    throw input_error({}, "dem.time_step", value(time_step), "must be >= 0 (0: automatic)");
  if (!(time_step_safety > 0.0 && time_step_safety <= 1.0))
    throw input_error({}, "dem.time_step_safety", value(time_step_safety), "must be in (0, 1]");
  if (!(damping >= 0.0 && damping < 1.0)) throw input_error({}, "dem.damping", value(damping), "must be in [0, 1)");
  if (!gravity.allFinite())
    throw input_error({}, "dem.gravity", fmt::format("[{}, {}, {}]", gravity[0], gravity[1], gravity[2]), "must be finite");
  if (!(verlet_margin > 0.0 && verlet_margin <= 10.0))
    throw input_error({}, "dem.verlet_margin", value(verlet_margin), "must be in (0, 10] (fraction of the smallest radius)");
  if (threads < 0) throw input_error({}, "dem.threads", fmt::format("{}", threads), "must be >= 0 (0: OpenMP default)");
  if (check_interval < 1) throw input_error({}, "dem.check_interval", fmt::format("{}", check_interval), "must be >= 1");
  if (!(max_overlap_ratio > 0.0 && max_overlap_ratio <= 1.0))
    throw input_error({}, "dem.max_overlap_ratio", value(max_overlap_ratio), "must be in (0, 1]");
}

}  // namespace p2f::dem
