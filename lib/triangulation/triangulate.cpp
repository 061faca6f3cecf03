/// \file The only translation unit that includes CGAL's triangulation headers.

#include "triangulation/triangulate.hpp"

#include "core/error.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/version.h>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <utility>
#include <vector>

namespace p2f::triangulation {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase0 = CGAL::Regular_triangulation_vertex_base_3<Kernel>;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_3<VertexRef, Kernel, VertexBase0>;
using CellBase0 = CGAL::Regular_triangulation_cell_base_3<
    Kernel, CGAL::Triangulation_cell_base_3<Kernel>, CGAL::Discard_hidden_points>;
using CellBase = CGAL::Triangulation_cell_base_with_info_3<CellIndex, Kernel, CellBase0>;
using Tds = CGAL::Triangulation_data_structure_3<VertexBase, CellBase>;
using Regular = CGAL::Regular_triangulation_3<Kernel, Tds>;
using WeightedPoint = Regular::Weighted_point;
using BarePoint = Kernel::Point_3;

void check_input(const particles::Packing& packing) {
  const auto& s = packing.spheres;
  if (!packing.box.is_valid())
    throw InputError(fmt::format("triangulation: invalid box ({}, {}, {}) .. ({}, {}, {})", packing.box.lo.x(),
                                 packing.box.lo.y(), packing.box.lo.z(), packing.box.hi.x(),
                                 packing.box.hi.y(), packing.box.hi.z()));
  if (s.empty()) throw InputError("triangulation: the packing has no sphere (empty box)");
  for (std::size_t i = 0; i < s.n(); ++i) {
    if (!s.position[i].allFinite() || !std::isfinite(s.radius[i]) || s.radius[i] <= 0)
      throw InputError(fmt::format("triangulation: sphere {} (id {}) has a non-finite centre or a radius <= 0",
                                   i, s.id[i]));
    if ((s.position[i].array() < packing.box.lo.array()).any() ||
        (s.position[i].array() > packing.box.hi.array()).any())
      throw InputError(fmt::format(
          "triangulation: the centre of sphere {} (id {}) at ({}, {}, {}) is outside the box", i, s.id[i],
          s.position[i].x(), s.position[i].y(), s.position[i].z()));
  }
}

/// The six wall spheres: radius F tangent to each wall plane from outside, centred on the
/// box's centre line normal to that wall.
std::vector<std::pair<WeightedPoint, VertexRef>> wall_spheres(const Box& box, Real factor) {
  const Real F = factor * box.size().maxCoeff();
  const Vec3 centre = 0.5 * (box.lo + box.hi);
  std::vector<std::pair<WeightedPoint, VertexRef>> out;
  for (int w = 0; w < n_walls; ++w) {
    Vec3 c = centre;
    const int a = wall_axis(w);
    c[a] = wall_is_max(w) ? box.hi[a] + F : box.lo[a] - F;
    out.emplace_back(WeightedPoint(BarePoint(c.x(), c.y(), c.z()), F * F), wall_vertex(w));
  }
  return out;
}

}  // namespace

std::string cgal_version() { return CGAL_VERSION_STR; }

static std::vector<std::pair<WeightedPoint, VertexRef>> weighted_points(const particles::Packing& packing,
                                                                 const TriangulationParams& params) {
  const auto& s = packing.spheres;
  std::vector<std::pair<WeightedPoint, VertexRef>> points = wall_spheres(packing.box, params.wall_sphere_factor);
  points.reserve(s.n() + n_walls);
  for (std::size_t i = 0; i < s.n(); ++i) {
    const Vec3& p = s.position[i];
    points.emplace_back(WeightedPoint(BarePoint(p.x(), p.y(), p.z()), s.radius[i] * s.radius[i]),
                        static_cast<VertexRef>(i));
  }
  return points;
}

double bare_insertion_seconds(const particles::Packing& packing, const TriangulationParams& params) {
  params.validate();
  check_input(packing);
  auto points = weighted_points(packing, params);
  const auto start = std::chrono::steady_clock::now();
  Regular rt;
  rt.insert(points.begin(), points.end());
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

PoreMesh triangulate(const particles::Packing& packing, const TriangulationParams& params) {
  params.validate();
  check_input(packing);
  const auto& s = packing.spheres;
  auto points = weighted_points(packing, params);
  Regular rt;
  rt.insert(points.begin(), points.end());  // spatially sorted range insertion

  PoreMesh mesh;
  mesh.box = packing.box;
  std::vector<char> is_vertex(s.n(), 0);
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v)
    if (!is_wall(v->info())) {
      is_vertex[static_cast<std::size_t>(v->info())] = 1;
      ++mesh.n_sphere_vertices;
    }
  for (std::size_t i = 0; i < s.n(); ++i)
    if (!is_vertex[i]) mesh.hidden_spheres.push_back(static_cast<std::int32_t>(i));

  // Number the cells that carry a pore: finite, with at least one sphere vertex.
  CellIndex next = 0;
  for (auto c = rt.all_cells_begin(); c != rt.all_cells_end(); ++c) {
    c->info() = no_cell;
    if (rt.is_infinite(c)) continue;
    bool has_sphere = false;
    for (int i = 0; i < 4; ++i) has_sphere |= !is_wall(c->vertex(i)->info());
    if (has_sphere) c->info() = next++;
  }
  mesh.cell_vertices.resize(static_cast<std::size_t>(next));
  mesh.cell_neighbours.resize(static_cast<std::size_t>(next));
  mesh.cell_walls.resize(static_cast<std::size_t>(next));
  for (auto c = rt.finite_cells_begin(); c != rt.finite_cells_end(); ++c) {
    const CellIndex k = c->info();
    if (k == no_cell) continue;
    auto& verts = mesh.cell_vertices[static_cast<std::size_t>(k)];
    auto& nbs = mesh.cell_neighbours[static_cast<std::size_t>(k)];
    std::uint8_t walls = 0;
    for (int i = 0; i < 4; ++i) {
      const VertexRef v = c->vertex(i)->info();
      verts[static_cast<std::size_t>(i)] = v;
      if (is_wall(v)) walls = static_cast<std::uint8_t>(walls | (1u << wall_of(v)));
      nbs[static_cast<std::size_t>(i)] = c->neighbor(i)->info();
    }
    mesh.cell_walls[static_cast<std::size_t>(k)] = walls;
  }
#ifndef NDEBUG
  if (!rt.is_valid()) throw RunError("triangulation: CGAL reports an invalid triangulation");
  if (const std::string problem = mesh.check_invariants(s.n()); !problem.empty())
    throw RunError("triangulation: invariant broken: " + problem);
#endif
  return mesh;
}

}  // namespace p2f::triangulation
