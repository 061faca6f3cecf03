#pragma once
/// \file Basic numeric vocabulary shared by every module.

#include <Eigen/Core>

#include <cstdint>

namespace p2f {

/// Floating-point type of every physical quantity.
using Real = double;
/// A point or vector in 3-D space [m, or the quantity's unit].
using Vec3 = Eigen::Vector3d;
/// Stable particle identifier (survives reordering of the particle arrays).
using ParticleId = std::int64_t;

/// Axis-aligned box [m].
struct Box {
  Vec3 lo = Vec3::Zero();  ///< Minimum corner [m].
  Vec3 hi = Vec3::Zero();  ///< Maximum corner [m].

  /// Edge lengths [m].
  Vec3 size() const { return hi - lo; }
  /// Volume [m^3].
  Real volume() const { return size().prod(); }
  /// True when every edge is strictly positive and finite.
  bool is_valid() const;
};

}  // namespace p2f
