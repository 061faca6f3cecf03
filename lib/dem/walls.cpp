#include "dem/walls.hpp"

#include "core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace p2f::dem {

const std::vector<std::string>& enum_names(WallMode) {
  static const std::vector<std::string> names{"fixed", "velocity", "stress"};
  return names;
}

Real WallState::area(int w) const {
  const Vec3 size = box.size();
  const int a = wall_axis(w);
  return size[(a + 1) % 3] * size[(a + 2) % 3];
}

void WallParams::validate() const {
  for (int w = 0; w < n_walls; ++w) {
    const WallControl& c = faces[static_cast<std::size_t>(w)];
    const std::string key = "walls." + wall_name(w);
    if (!std::isfinite(c.velocity))
      throw input_error({}, key + ".velocity", fmt::format("{}", c.velocity), "must be finite");
    if (!(c.target_stress >= 0.0 && std::isfinite(c.target_stress)))
      throw input_error({}, key + ".target_stress", fmt::format("{}", c.target_stress), "must be finite and >= 0");
    if (!(c.servo_gain > 0.0 && c.servo_gain <= 1.0))
      throw input_error({}, key + ".servo_gain", fmt::format("{}", c.servo_gain), "must be in (0, 1]");
    if (!(c.max_velocity >= 0.0 && std::isfinite(c.max_velocity)))
      throw input_error({}, key + ".max_velocity", fmt::format("{}", c.max_velocity), "must be finite and >= 0");
  }
  if (!(friction_angle >= 0.0 && friction_angle < std::numbers::pi / 2))
    throw input_error({}, "walls.friction_angle", fmt::format("{} rad", friction_angle), "must be in [0, 90) deg");
}

std::array<Real, n_walls> wall_velocities(const WallParams& params, const WallState& state, Real dt,
                                          Real max_step) {
  std::array<Real, n_walls> v{};
  for (int w = 0; w < n_walls; ++w) {
    const std::size_t k = static_cast<std::size_t>(w);
    const WallControl& c = params.faces[k];
    switch (c.mode) {
      case WallMode::fixed: v[k] = 0.0; break;
      case WallMode::velocity: v[k] = c.velocity; break;
      case WallMode::stress: {
        const Real vmax = c.max_velocity > 0.0 ? c.max_velocity : max_step / dt;
        const Real error = state.force[k] - c.target_stress * state.area(w);  // > 0: too much load
        // Without contacts the wall approaches at full speed; otherwise it moves by the
        // displacement that would cancel the force error at the current contact stiffness.
        const Real speed = state.stiffness[k] > 0.0 ? c.servo_gain * error / (state.stiffness[k] * dt)
                                                   : (error > 0.0 ? vmax : -vmax);
        v[k] = std::clamp(speed, -vmax, vmax);
        break;
      }
    }
  }
  return v;
}

}  // namespace p2f::dem
