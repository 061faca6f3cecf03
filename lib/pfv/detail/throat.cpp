#include "pfv/detail/throat.hpp"

#include "geometry/measures.hpp"

#include <algorithm>
#include <cmath>
#include <span>

namespace p2f::pfv::detail {

using triangulation::is_wall;
using triangulation::VertexRef;
using triangulation::project_onto_wall;
using triangulation::wall_of;

namespace {

/// Distance from point c to segment [a, b].
Real segment_distance(const Vec3& c, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const Real len2 = d.squaredNorm();
  const Real t = len2 > 0 ? std::clamp((c - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (a + t * d - c).norm();
}

/// Area of the disc (c, r) inside the polygon, c being the polygon's vertex `slot`. When the
/// disc reaches none of the edges away from c it is the sector between the two edges at c
/// (the common case, and far cheaper); otherwise the exact intersection.
Real corner_disc_area(const Vec3& c, Real r, std::span<const Vec3> poly, int slot) {
  const int n = static_cast<int>(poly.size());
  bool sector = true;
  for (int e = 0; e < n && sector; ++e) {
    const int f = (e + 1) % n;
    if (e == slot || f == slot) continue;
    sector = segment_distance(c, poly[static_cast<std::size_t>(e)], poly[static_cast<std::size_t>(f)]) >= r;
  }
  if (!sector) return geometry::disc_polygon_area(c, r, poly);
  const Vec3& prev = poly[static_cast<std::size_t>((slot + n - 1) % n)];
  const Vec3& next = poly[static_cast<std::size_t>((slot + 1) % n)];
  return 0.5 * r * r * geometry::interior_angle(c, prev, next);
}

}  // namespace

FacetPolygon facet_polygon(const std::array<VertexRef, 3>& facet, const particles::ParticleSet& sp,
                           const Box& box) {
  FacetPolygon f;
  std::array<int, 3> walls{};
  for (VertexRef v : facet) {
    if (is_wall(v)) walls[static_cast<std::size_t>(f.n_walls++)] = wall_of(v);
    else f.spheres[static_cast<std::size_t>(f.n_spheres++)] = v;
  }
  auto P = [&](int m) { return sp.position[static_cast<std::size_t>(f.spheres[static_cast<std::size_t>(m)])]; };
  auto put = [&](const Vec3& p) { f.points[static_cast<std::size_t>(f.n_points++)] = p; };
  switch (f.n_spheres) {
    case 3:
      for (int m = 0; m < 3; ++m) {
        f.sphere_slot[static_cast<std::size_t>(m)] = m;
        put(P(m));
      }
      break;
    case 2:  // A, B, B', A'
      f.sphere_slot = {0, 1, 0};
      put(P(0));
      put(P(1));
      put(project_onto_wall(P(1), walls[0], box));
      put(project_onto_wall(P(0), walls[0], box));
      break;
    case 1:  // A, A1, A12, A2
      f.sphere_slot = {0, 0, 0};
      put(P(0));
      put(project_onto_wall(P(0), walls[0], box));
      put(project_onto_wall(project_onto_wall(P(0), walls[0], box), walls[1], box));
      put(project_onto_wall(P(0), walls[1], box));
      break;
    default: break;  // three walls: no polygon
  }
  return f;
}

Throat compute_throat(const std::array<VertexRef, 3>& facet, const Vec3& pa, const Vec3& pb,
                      const particles::ParticleSet& sp, const Box& box, const FlowParams& params,
                      ThroatShares* shares) {
  Throat t;
  const FacetPolygon f = facet_polygon(facet, sp, box);
  t.n_wall_vertices = static_cast<std::int8_t>(f.n_walls);
  if (f.n_spheres == 0) return t;
  const std::span<const Vec3> poly(f.points.data(), static_cast<std::size_t>(f.n_points));
  Vec3 S = Vec3::Zero();
  for (int m = 1; m + 1 < f.n_points; ++m)
    S += geometry::triangle_area_vector(poly[0], poly[static_cast<std::size_t>(m)], poly[static_cast<std::size_t>(m) + 1]);
  const Real area = S.norm();
  if (shares) {
    shares->area_vector = S;
    shares->n_spheres = f.n_spheres;
  }
  if (area == 0) return t;
  const Vec3 n = S / area;
  // The throat region is the two pyramids (polygon, pa) and (polygon, pb) added together, as in
  // the reference implementation, also when a power centre lies beyond the facet (possible in
  // a regular triangulation next to a large sphere). Taking their difference in that case
  // (the literal |S.(pa - pb)|/3) moves K of a bi-disperse packing away from the reference
  // by 1-2 % (measured on the 800 and 5 000 sphere packings of benchmarks/perm).
  const Real ha = std::abs(n.dot(pa - poly[0])), hb = std::abs(n.dot(pb - poly[0]));
  Real discs = 0, solid = 0, wetted = 0;
  for (int m = 0; m < f.n_spheres; ++m) {
    const Vec3& c = sp.position[static_cast<std::size_t>(f.spheres[static_cast<std::size_t>(m)])];
    const Real r = sp.radius[static_cast<std::size_t>(f.spheres[static_cast<std::size_t>(m)])];
    // The polygon corner of sphere m and its two neighbours along the polygon.
    const int slot = f.sphere_slot[static_cast<std::size_t>(m)];
    const Real disc = corner_disc_area(c, r, poly, slot);
    discs += disc;
    const Vec3& prev = poly[static_cast<std::size_t>((slot + f.n_points - 1) % f.n_points)];
    const Vec3& next = poly[static_cast<std::size_t>((slot + 1) % f.n_points)];
    const Real omega = geometry::solid_angle(c, prev, next, pa) + geometry::solid_angle(c, prev, next, pb);
    solid += omega * r * r * r / 3.0;
    wetted += omega * r * r;
    if (shares) {
      shares->sphere[static_cast<std::size_t>(m)] = f.spheres[static_cast<std::size_t>(m)];
      shares->disc[static_cast<std::size_t>(m)] = disc;
      shares->wetted[static_cast<std::size_t>(m)] = omega * r * r;
    }
  }
  t.fluid_area = area - discs;
  t.length = (pa - pb).norm();
  const Real pore_volume = area * (ha + hb) / 3.0 - solid;
  if (!(t.fluid_area > 0) || !(pore_volume > 0) || !(wetted > 0) || !(t.length > 0)) return t;
  t.hydraulic_radius = pore_volume / wetted;
  if (params.wall_radius_correction && f.n_walls > 0) t.hydraulic_radius *= std::pow(2.0, -0.25 * f.n_walls);
  t.conductance = params.conductance_factor * t.fluid_area * t.hydraulic_radius * t.hydraulic_radius /
                  (2.0 * params.viscosity * t.length);
  return t;
}

}  // namespace p2f::pfv::detail
