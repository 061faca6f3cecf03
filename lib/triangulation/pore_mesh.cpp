#include "triangulation/pore_mesh.hpp"

#include "core/error.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace p2f::triangulation {

void TriangulationParams::validate() const {
  if (!(wall_sphere_factor >= 1e2 && wall_sphere_factor <= 1e7))
    throw input_error({}, "triangulation.wall_sphere_factor", fmt::format("{}", wall_sphere_factor),
                      "must be in [1e2, 1e7]");
}

int PoreMesh::n_wall_vertices(CellIndex k) const {
  int n = 0;
  for (VertexRef v : cell_vertices[static_cast<std::size_t>(k)]) n += is_wall(v) ? 1 : 0;
  return n;
}

int PoreMesh::neighbour_slot(CellIndex k, CellIndex j) const {
  const auto& nb = cell_neighbours[static_cast<std::size_t>(k)];
  for (int i = 0; i < 4; ++i)
    if (nb[static_cast<std::size_t>(i)] == j) return i;
  return -1;
}

std::int64_t PoreMesh::n_inner_facets() const {
  std::int64_t n = 0;
  for (const auto& nb : cell_neighbours)
    for (CellIndex j : nb) n += j != no_cell ? 1 : 0;
  return n / 2;
}

std::string PoreMesh::check_invariants(std::size_t n_spheres) const {
  const std::size_t n = n_cells();
  if (cell_neighbours.size() != n || cell_walls.size() != n) return "per-cell arrays differ in size";
  for (std::size_t k = 0; k < n; ++k) {
    auto v = cell_vertices[k];
    for (VertexRef x : v)
      if (x >= static_cast<VertexRef>(n_spheres) || x < wall_vertex(n_walls - 1))
        return fmt::format("cell {}: vertex {} out of range", k, x);
    std::sort(v.begin(), v.end());
    if (std::adjacent_find(v.begin(), v.end()) != v.end()) return fmt::format("cell {}: repeated vertex", k);
    for (int i = 0; i < 4; ++i) {
      const CellIndex j = cell_neighbours[k][static_cast<std::size_t>(i)];
      if (j == no_cell) continue;
      if (j < 0 || static_cast<std::size_t>(j) >= n) return fmt::format("cell {}: neighbour {} out of range", k, j);
      const int back = neighbour_slot(j, static_cast<CellIndex>(k));
      if (back < 0) return fmt::format("cell {}: neighbour {} does not point back", k, j);
      // The shared facet: all vertices but the opposite one, identical in both cells.
      std::array<VertexRef, 3> a{}, b{};
      for (int m = 0, p = 0, q = 0; m < 4; ++m) {
        if (m != i) a[static_cast<std::size_t>(p++)] = cell_vertices[k][static_cast<std::size_t>(m)];
        if (m != back) b[static_cast<std::size_t>(q++)] = cell_vertices[static_cast<std::size_t>(j)][static_cast<std::size_t>(m)];
      }
      std::sort(a.begin(), a.end());
      std::sort(b.begin(), b.end());
      if (a != b) return fmt::format("cells {} and {}: shared facet differs", k, j);
    }
  }
  return {};
}

}  // namespace p2f::triangulation
