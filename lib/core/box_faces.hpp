#pragma once
/// \file The six faces of an axis-aligned box (the walls of every sample), shared by the DEM
/// walls and the pore mesh's wall vertices.

#include "core/types.hpp"

#include <string>

namespace p2f {

/// The six walls of the box, in this order: x_min, x_max, y_min, y_max, z_min, z_max.
enum Wall : int { x_min = 0, x_max = 1, y_min = 2, y_max = 3, z_min = 4, z_max = 5 };
inline constexpr int n_walls = 6;

/// Axis (0, 1, 2) normal to wall w.
constexpr int wall_axis(int w) { return w / 2; }
/// True for the walls at the box's maximum coordinate.
constexpr bool wall_is_max(int w) { return w % 2 == 1; }
/// Outward normal sign of wall w along its axis: -1 for a min wall, +1 for a max wall.
constexpr Real wall_sign(int w) { return wall_is_max(w) ? 1.0 : -1.0; }
/// Name: "x_min", ..., "z_max".
std::string wall_name(int w);
/// Wall index of a name ("x_min", ...), or -1.
int wall_from_name(const std::string& name);
/// Coordinate of wall w's plane along its axis [m].
inline Real wall_coordinate(int w, const Box& box) {
  return wall_is_max(w) ? box.hi[wall_axis(w)] : box.lo[wall_axis(w)];
}
/// Orthogonal projection of p onto the plane of wall w [m].
inline Vec3 project_onto_wall(Vec3 p, int w, const Box& box) {
  p[wall_axis(w)] = wall_coordinate(w, box);
  return p;
}

}  // namespace p2f
