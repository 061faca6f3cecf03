#pragma once
/// \file The vertices of a cell or facet split into spheres and walls (private to pfv).

#include "triangulation/pore_mesh.hpp"

#include <array>
#include <cstdint>

namespace p2f::pfv::detail {

struct Split {
  std::array<std::int32_t, 4> spheres{};
  std::array<int, 4> walls{};
  /// Slot of each sphere / wall in the cell's vertex array.
  std::array<int, 4> sphere_slot{}, wall_slot{};
  int n_spheres = 0, n_walls = 0;
};

template <std::size_t N>
Split split(const std::array<triangulation::VertexRef, N>& v) {
  Split s;
  for (std::size_t i = 0; i < N; ++i) {
    const triangulation::VertexRef x = v[i];
    if (triangulation::is_wall(x)) {
      s.wall_slot[static_cast<std::size_t>(s.n_walls)] = static_cast<int>(i);
      s.walls[static_cast<std::size_t>(s.n_walls++)] = triangulation::wall_of(x);
    } else {
      s.sphere_slot[static_cast<std::size_t>(s.n_spheres)] = static_cast<int>(i);
      s.spheres[static_cast<std::size_t>(s.n_spheres++)] = x;
    }
  }
  return s;
}

}  // namespace p2f::pfv::detail
