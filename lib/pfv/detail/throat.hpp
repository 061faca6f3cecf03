#pragma once
/// \file Geometry and conductance of one throat (private to pfv; exposed for tests).

#include "pfv/pore_geometry.hpp"

namespace p2f::pfv::detail {

/// The facet polygon of a throat: its three vertices, with each wall vertex replaced by the
/// projections of the facet's sphere centres onto that wall (a triangle, a trapezoid for one
/// wall, a rectangle for two). `sphere_slot[m]` is the index in `points` of sphere m.
struct FacetPolygon {
  std::array<Vec3, 4> points{};
  int n_points = 0;
  std::array<std::int32_t, 3> spheres{};
  std::array<int, 3> sphere_slot{};
  int n_spheres = 0;
  int n_walls = 0;
};

/// Builds the polygon of a facet (three vertex references).
FacetPolygon facet_polygon(const std::array<triangulation::VertexRef, 3>& facet,
                           const particles::ParticleSet& spheres, const Box& box);

/// Throat between power centres pa and pb through `facet` (docs/model.md section 3):
/// A_f = |S| - sum of the sphere discs inside the polygon; the throat region is the bipyramid
/// (polygon, pa, pb) (its two pyramids added even when a power centre lies beyond the facet),
/// whose pore volume V_t and wetted surface S_t subtract and sum the sphere sectors at the
/// polygon's sphere corners; R_h = V_t / S_t (times 2^-1/4 per wall vertex
/// when asked), L = |pa - pb|, g = factor A_f R_h^2 / (2 mu L). A throat whose fluid area, pore
/// volume or wetted surface is not positive is closed (g = 0). cell_a and cell_b are left 0.
/// `shares`, when given, receives the facet's vector area and the disc and wetted areas of its
/// spheres.
Throat compute_throat(const std::array<triangulation::VertexRef, 3>& facet, const Vec3& pa,
                      const Vec3& pb, const particles::ParticleSet& spheres, const Box& box,
                      const FlowParams& params, ThroatShares* shares = nullptr);

}  // namespace p2f::pfv::detail
