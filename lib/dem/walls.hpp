#pragma once
/// \file The six walls of the box: fixed, moving at an imposed velocity, or servo-controlled to a
/// target normal stress (docs/model.md section 1).
///
/// Each wall is a plane normal to its axis; only its coordinate moves. Velocities are along the
/// wall's OUTWARD normal (a positive velocity opens the box). Stresses are compressive positive:
/// the normal force the spheres exert on the wall divided by the wall's current area.

#include "core/box_faces.hpp"
#include "core/state_fields.hpp"
#include "core/types.hpp"

#include <array>
#include <string>
#include <vector>

namespace p2f::dem {

/// How a wall moves.
enum class WallMode { fixed, velocity, stress };

/// Control of one wall (YAML `walls.<name>`).
struct WallControl {
  WallMode mode = WallMode::fixed;
  /// Outward normal velocity for `velocity` [m/s].
  Real velocity = 0.0;
  /// Target normal stress for `stress` [Pa], compressive positive, >= 0.
  Real target_stress = 0.0;
  /// Servo gain [-], in (0, 1]: each step the wall moves by gain x (force error) / (stiffness of
  /// its contacts), bounded by max_velocity.
  Real servo_gain = 0.2;
  /// Largest servo speed [m/s]; 0: 1e-3 smallest radius per time step.
  Real max_velocity = 0.0;
};

/// The walls of a sample (YAML section `walls`).
struct WallParams {
  /// Per wall, in Wall order (x_min, x_max, ..., z_max).
  std::array<WallControl, n_walls> faces{};
  /// Sphere-wall friction angle [rad], in [0, pi/2); 0: frictionless walls.
  Real friction_angle = 0.0;

  /// Throws InputError (without location) naming the first rule broken.
  void validate() const;
};

/// The walls' state during a run.
struct WallState {
  Box box;                                      ///< Current wall positions [m].
  std::array<Real, n_walls> velocity{};         ///< Outward velocity of the last step [m/s].
  std::array<Real, n_walls> force{};            ///< Normal force of the spheres (+ external) on each wall [N].
  std::array<Real, n_walls> stiffness{};        ///< Sum of the normal stiffnesses in contact [N/m].
  std::array<Real, n_walls> displacement{};     ///< Outward displacement since the start [m].
  /// Outward force on each wall from outside the DEM (the fluid), included in `force` [N].
  std::array<Real, n_walls> external_force{};

  /// Area of wall w in the current box [m^2].
  Real area(int w) const;
  /// Normal stress on wall w [Pa], compressive positive.
  Real stress(int w) const { return force[static_cast<std::size_t>(w)] / area(w); }
};

/// Outward velocities [m/s] the walls take for the next step, from their controls and the wall
/// forces of this step. `max_step` [m] is the default servo bound per step (max_velocity = 0).
std::array<Real, n_walls> wall_velocities(const WallParams& params, const WallState& state, Real dt,
                                          Real max_step);

/// "fixed", "velocity", "stress", indexed by the enum's value.
const std::vector<std::string>& enum_names(WallMode);

template <class Self, class V>
  requires state::Of<Self, WallControl>
void describe(Self& c, V& v) {
  v.field("mode", c.mode, "1");
  v.field("velocity", c.velocity, "m/s");
  v.field("target_stress", c.target_stress, "Pa");
  v.field("servo_gain", c.servo_gain, "1");
  v.field("max_velocity", c.max_velocity, "m/s");
}

template <class Self, class V>
  requires state::Of<Self, WallParams>
void describe(Self& p, V& v) {
  for (int w = 0; w < n_walls; ++w) v.group(wall_name(w), p.faces[static_cast<std::size_t>(w)]);
  v.field("friction_angle", p.friction_angle, "rad");
}

/// Per-wall arrays in the order x_min, x_max, ..., z_max.
template <class Self, class V>
  requires state::Of<Self, WallState>
void describe(Self& s, V& v) {
  v.group("box", s.box);
  v.field("velocity", s.velocity, "m/s");
  v.field("force", s.force, "N");
  v.field("stiffness", s.stiffness, "N/m");
  v.field("displacement", s.displacement, "m");
  v.field("external_force", s.external_force, "N");
}

}  // namespace p2f::dem
