/// \file The only translation unit that includes CGAL's triangulation headers.

#include "triangulation/triangulate.hpp"

#include "core/error.hpp"
#include "core/memory.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Periodic_3_regular_triangulation_3.h>
#include <CGAL/Periodic_3_regular_triangulation_traits_3.h>
#include <CGAL/Periodic_3_triangulation_ds_cell_base_3.h>
#include <CGAL/Periodic_3_triangulation_ds_vertex_base_3.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/version.h>
#include <fmt/format.h>

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <limits>
#include <optional>
#include <cmath>
#include <unordered_map>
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

// The periodic regular triangulation (CGAL 5.5: a cubic domain, weights below 1/64 of its
// squared edge).
using PeriodicTraits = CGAL::Periodic_3_regular_triangulation_traits_3<Kernel>;
using PeriodicVertex = CGAL::Regular_triangulation_vertex_base_3<PeriodicTraits,
                                                                 CGAL::Periodic_3_triangulation_ds_vertex_base_3<>>;
using PeriodicCell = CGAL::Triangulation_cell_base_with_info_3<
    CellIndex, PeriodicTraits,
    CGAL::Regular_triangulation_cell_base_3<PeriodicTraits, CGAL::Periodic_3_triangulation_ds_cell_base_3<>>>;
using PeriodicTds = CGAL::Triangulation_data_structure_3<PeriodicVertex, PeriodicCell>;
using Periodic = CGAL::Periodic_3_regular_triangulation_3<PeriodicTraits, PeriodicTds>;

void check_input(const particles::Packing& packing) {
  const auto& s = packing.spheres;
  if (!packing.box.is_valid())
    throw InputError(fmt::format("triangulation: invalid box ({}, {}, {}) .. ({}, {}, {})", packing.box.lo.x(),
                                 packing.box.lo.y(), packing.box.lo.z(), packing.box.hi.x(),
                                 packing.box.hi.y(), packing.box.hi.z()));
  if (s.empty()) throw InputError("triangulation: the packing has no sphere (empty box)");
  // Sizes before anything is allocated: PoreMesh indexes vertices and cells with 32-bit integers
  // (about 6.7 cells a sphere, 27 images a sphere in a periodic cell), and the mesh with its
  // pore geometry and solve takes about 4 kB a sphere (perm's peak at 20 000 spheres); 2 kB is
  // the bound, so a packing refused here could not have been meshed.
  const double vertices = static_cast<double>(s.n()) * (packing.all_periodic() ? 27.0 : 1.0);
  if (8.0 * vertices > static_cast<double>(std::numeric_limits<CellIndex>::max()))
    throw InputError(fmt::format("triangulation: {} spheres{} give about {:.3g} cells, more than the "
                                 "{} that the pore mesh's 32-bit cell indices count",
                                 s.n(), packing.all_periodic() ? " (with their periodic images)" : "",
                                 8.0 * vertices, std::numeric_limits<CellIndex>::max()));
  check_fits_in_memory(fmt::format("triangulation: the pore mesh of {} spheres", s.n()), s.n(), 2000);
  for (std::size_t i = 0; i < s.n(); ++i) {
    if (!s.position[i].allFinite() || !std::isfinite(s.radius[i]) || s.radius[i] <= 0)
      throw InputError(fmt::format("triangulation: sphere {} (id {}) has a non-finite centre or a radius <= 0",
                                   i, s.id[i]));
    if (packing.all_periodic()) continue;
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

namespace {

/// The periodic cell's edge: the box must be a cube (CGAL 5.5's periodic triangulations), to
/// 1e-12 relative (the x edge is used for all three).
Real cubic_edge(const Box& box) {
  const Vec3 e = box.size();
  if (std::abs(e.y() - e.x()) > 1e-12 * e.x() || std::abs(e.z() - e.x()) > 1e-12 * e.x())
    throw InputError(fmt::format(
        "periodic triangulation: the box is {:g} x {:g} x {:g} m, not a cube: the periodic pore mesh "
        "(CGAL's Periodic_3_regular_triangulation_3) needs a cubic cell", e.x(), e.y(), e.z()));
  return e.x();
}

/// Sphere i's centre wrapped into [lo, lo + L) along each axis, and the number of edges it was
/// moved by (wrapped = given - wraps L).
std::pair<Vec3, std::array<std::int32_t, 3>> wrap(const Vec3& p, const Box& box, Real L) {
  Vec3 w;
  std::array<std::int32_t, 3> n{};
  for (int a = 0; a < 3; ++a) {
    const Real k = std::floor((p[a] - box.lo[a]) / L);
    if (std::abs(k) > 1e6)
      throw InputError(fmt::format("periodic triangulation: a centre at {} m on axis {} is more than 1e6 cells "
                                   "from the box", p[a], "xyz"[a]));
    n[static_cast<std::size_t>(a)] = static_cast<std::int32_t>(k);
    w[a] = p[a] - k * L;
    if (w[a] >= box.lo[a] + L) {  // round-off at the upper face
      w[a] = box.lo[a];
      ++n[static_cast<std::size_t>(a)];
    }
    if (w[a] < box.lo[a]) w[a] = box.lo[a];
  }
  return {w, n};
}

PoreMesh triangulate_periodic(const particles::Packing& packing) {
  const auto& s = packing.spheres;
  const Box& box = packing.box;
  const Real L = cubic_edge(box);
  std::vector<WeightedPoint> points;
  std::vector<std::array<std::int32_t, 3>> wraps(s.n());
  points.reserve(s.n());
  for (std::size_t i = 0; i < s.n(); ++i) {
    if (!(s.radius[i] < L / 8))
      throw InputError(fmt::format(
          "periodic triangulation: sphere {} (id {}) has radius {:g} m, not below 1/8 of the cell edge "
          "{:g} m (CGAL's periodic triangulation requires it): use a larger periodic cell, e.g. the "
          "unit cell of an array repeated 5 times along each axis", i, s.id[i], s.radius[i], L));
    const auto [w, n] = wrap(s.position[i], box, L);
    wraps[i] = n;
    points.emplace_back(BarePoint(w.x(), w.y(), w.z()), s.radius[i] * s.radius[i]);
  }
  // Sphere of each vertex, found by its exact weighted point.
  std::vector<std::pair<std::array<double, 4>, std::int32_t>> lookup(s.n());
  for (std::size_t i = 0; i < s.n(); ++i) {
    const auto& p = points[i];
    lookup[i] = {{p.x(), p.y(), p.z(), p.weight()}, static_cast<std::int32_t>(i)};
  }
  std::sort(lookup.begin(), lookup.end());
  auto sphere_of = [&](const WeightedPoint& p) {
    const std::array<double, 4> key{p.x(), p.y(), p.z(), p.weight()};
    const auto it = std::lower_bound(lookup.begin(), lookup.end(), std::make_pair(key, std::int32_t{-1}));
    if (it == lookup.end() || it->first != key) throw RunError("periodic triangulation: a vertex matches no sphere");
    return it->second;
  };

  Periodic pt(Periodic::Iso_cuboid(box.lo.x(), box.lo.y(), box.lo.z(), box.lo.x() + L, box.lo.y() + L,
                                   box.lo.z() + L));
  // Dummy points first (CGAL's large-point-set mode): a 1-sheeted covering at once, then
  // spatially sorted insertion; 13 % faster than random insertion until the covering on a
  // random packing of 160 000 spheres, and 35 x on degenerate arrays (co-spherical points).
  pt.insert(points.begin(), points.end(), true);
  if (!pt.is_1_cover())
    throw PeriodicCoverError(fmt::format("periodic triangulation: {} spheres are too few for a periodic pore mesh of "
                                 "this cell (CGAL could not reach its 1-sheeted covering); use a larger cell",
                                 s.n()));
  PoreMesh mesh;
  mesh.box = Box{box.lo, box.lo + Vec3::Constant(L)};
  mesh.periodic = true;
  std::vector<char> is_vertex(s.n(), 0);
  for (auto v = pt.vertices_begin(); v != pt.vertices_end(); ++v) {
    const std::int32_t i = sphere_of(v->point());
    if (!is_vertex[static_cast<std::size_t>(i)]) ++mesh.n_sphere_vertices;
    is_vertex[static_cast<std::size_t>(i)] = 1;
  }
  for (std::size_t i = 0; i < s.n(); ++i)
    if (!is_vertex[i]) mesh.hidden_spheres.push_back(static_cast<std::int32_t>(i));

  CellIndex next = 0;
  for (auto c = pt.cells_begin(); c != pt.cells_end(); ++c) c->info() = next++;
  const auto n = static_cast<std::size_t>(next);
  mesh.cell_vertices.resize(n);
  mesh.cell_neighbours.resize(n);
  mesh.cell_walls.assign(n, 0);
  mesh.neighbour_shift.resize(n);
  // Images numbered in order of first appearance; key (sphere, offset + 2 per axis in 0..4).
  std::unordered_map<std::uint64_t, std::int32_t> image_of;
  image_of.reserve(s.n() * 3 / 2);
  auto image = [&](std::int32_t sphere, const Periodic::Offset& off) {
    const std::array<int, 3> o{off.x(), off.y(), off.z()};
    for (int a : o)
      if (a < -2 || a > 2) throw RunError("periodic triangulation: an offset outside [-2, 2]");
    const std::uint64_t key = static_cast<std::uint64_t>(sphere) * 125 +
                              static_cast<std::uint64_t>((o[0] + 2) * 25 + (o[1] + 2) * 5 + (o[2] + 2));
    const auto [it, added] = image_of.try_emplace(key, static_cast<std::int32_t>(mesh.images.size()));
    if (added) {
      const auto& w = wraps[static_cast<std::size_t>(sphere)];
      mesh.images.push_back(Image{sphere, {o[0] - w[0], o[1] - w[1], o[2] - w[2]}});
    }
    return it->second;
  };
  for (auto c = pt.cells_begin(); c != pt.cells_end(); ++c) {
    const auto k = static_cast<std::size_t>(c->info());
    for (int i = 0; i < 4; ++i) {
      const auto pp = pt.periodic_point(c, i);
      mesh.cell_vertices[k][static_cast<std::size_t>(i)] = image(sphere_of(pp.first), pp.second);
      const auto nb = c->neighbor(i);
      mesh.cell_neighbours[k][static_cast<std::size_t>(i)] = nb->info();
      const int shared = (i + 1) % 4;
      const auto here = pt.periodic_point(c, shared).second;
      const auto there = pt.periodic_point(nb, nb->index(c->vertex(shared))).second;
      mesh.neighbour_shift[k][static_cast<std::size_t>(i)] =
          Shift{static_cast<std::int8_t>(here.x() - there.x()), static_cast<std::int8_t>(here.y() - there.y()),
                static_cast<std::int8_t>(here.z() - there.z())};
    }
  }
#ifndef NDEBUG
  if (!pt.is_valid()) throw RunError("periodic triangulation: CGAL reports an invalid triangulation");
  if (const std::string problem = mesh.check_invariants(s.n()); !problem.empty())
    throw RunError("periodic triangulation: invariant broken: " + problem);
#endif
  return mesh;
}

/// A vertex of the extended triangulation of a periodic packing: sphere `sphere` translated by
/// `offset` cell edges (from its wrapped centre).
struct Translate {
  std::int32_t sphere;
  std::array<std::int32_t, 3> offset;
};

/// The vertices of a cell as (sphere, offset relative to the cell's smallest sphere), sorted: one
/// key per class of translates.
using CellKey = std::array<std::int64_t, 4>;

struct CellKeyHash {
  std::size_t operator()(const CellKey& k) const {
    std::size_t h = 1469598103934665603ull;
    for (std::int64_t x : k) h = (h ^ static_cast<std::size_t>(x)) * 1099511628211ull;
    return h;
  }
};

/// The periodic mesh of a non-cubic cell (or one with spheres CGAL's periodic triangulation
/// cannot take): the regular triangulation of the spheres and their translates within `margin`
/// of the cell. A cell of it is kept when its smallest sphere is the untranslated one (one
/// representative per class of translates); its neighbours are found as translates of kept
/// cells. Empty when the margin is too thin (a neighbour that is no kept cell's translate, or an
/// orthosphere that reaches past the margin): the caller widens it.
std::optional<PoreMesh> triangulate_with_translates(const particles::Packing& packing, const Vec3& edge,
                                                    const std::vector<Vec3>& wrapped,
                                                    const std::vector<std::array<std::int32_t, 3>>& wraps, Real margin) {
  const auto& s = packing.spheres;
  const Vec3 lo = packing.box.lo, hi = packing.box.lo + edge;
  PoreMesh mesh;
  mesh.box = Box{lo, hi};
  mesh.periodic = true;
  if (packing.sheared()) {
    mesh.shear_flow = packing.shear_flow;
    mesh.shear_gradient = packing.shear_gradient;
    mesh.shear_offset = packing.shear_offset;
  }
  const auto place = [&](const Translate& t) -> Vec3 {  // (a Vec3, not an Eigen expression over a temporary)
    return wrapped[static_cast<std::size_t>(t.sphere)] + mesh.translation(t.offset);
  };
  std::array<int, 3> reach{};
  for (int a = 0; a < 3; ++a) reach[static_cast<std::size_t>(a)] = static_cast<int>(std::ceil(margin / edge[a]));
  // A sheared cell's translates k periods up g are also moved by k offsets (|offset| <= L_f / 2)
  // along f: that many more translates along f reach the margin.
  if (mesh.sheared())
    reach[static_cast<std::size_t>(mesh.shear_flow)] += (reach[static_cast<std::size_t>(mesh.shear_gradient)] + 1) / 2 + 1;
  std::vector<Translate> translates;
  std::vector<std::pair<WeightedPoint, VertexRef>> points;
  for (std::size_t i = 0; i < s.n(); ++i)
    for (int ox = -reach[0]; ox <= reach[0]; ++ox)
      for (int oy = -reach[1]; oy <= reach[1]; ++oy)
        for (int oz = -reach[2]; oz <= reach[2]; ++oz) {
          const Translate t{static_cast<std::int32_t>(i), {ox, oy, oz}};
          const Vec3 p = place(t);
          if ((p.array() < (lo.array() - margin)).any() || (p.array() >= (hi.array() + margin)).any()) continue;
          points.emplace_back(WeightedPoint(BarePoint(p.x(), p.y(), p.z()), s.radius[i] * s.radius[i]),
                              static_cast<VertexRef>(translates.size()));
          translates.push_back(t);
        }
  Regular rt;
  rt.insert(points.begin(), points.end());
  // The smallest sphere of a cell and its offset; the class key.
  auto key_of = [&](Regular::Cell_handle c, std::array<std::int32_t, 3>& base) {
    int m = 0;
    for (int i = 1; i < 4; ++i)
      if (translates[static_cast<std::size_t>(c->vertex(i)->info())].sphere <
          translates[static_cast<std::size_t>(c->vertex(m)->info())].sphere)
        m = i;
    base = translates[static_cast<std::size_t>(c->vertex(m)->info())].offset;
    CellKey k{};
    for (int i = 0; i < 4; ++i) {
      const Translate& t = translates[static_cast<std::size_t>(c->vertex(i)->info())];
      std::int64_t code = t.sphere;
      for (int a = 0; a < 3; ++a) code = code * 16 + (t.offset[static_cast<std::size_t>(a)] - base[static_cast<std::size_t>(a)] + 8);
      k[static_cast<std::size_t>(i)] = code;
    }
    std::sort(k.begin(), k.end());
    return k;
  };
  std::unordered_map<CellKey, CellIndex, CellKeyHash> kept;
  std::vector<Regular::Cell_handle> cells;
  for (auto c = rt.finite_cells_begin(); c != rt.finite_cells_end(); ++c) {
    std::array<std::int32_t, 3> base{};
    const CellKey k = key_of(c, base);
    if (base != std::array<std::int32_t, 3>{0, 0, 0}) continue;
    if (!kept.emplace(k, static_cast<CellIndex>(cells.size())).second) return std::nullopt;  // a duplicated class
    cells.push_back(c);
  }
  const std::size_t n = cells.size();
  mesh.cell_vertices.resize(n);
  mesh.cell_neighbours.resize(n);
  mesh.cell_walls.assign(n, 0);
  mesh.neighbour_shift.resize(n);
  std::unordered_map<std::uint64_t, std::int32_t> image_of;
  std::vector<char> is_vertex(s.n(), 0);
  const Real r_max = *std::max_element(s.radius.begin(), s.radius.end());
  for (std::size_t k = 0; k < n; ++k) {
    const auto c = cells[k];
    // The orthosphere must stay clear of the spheres the margin left out.
    Eigen::Matrix3d A;
    Vec3 rhs;
    const Translate& t0 = translates[static_cast<std::size_t>(c->vertex(0)->info())];
    const Vec3 p0 = place(t0);
    const Real w0 = s.radius[static_cast<std::size_t>(t0.sphere)] * s.radius[static_cast<std::size_t>(t0.sphere)];
    for (int i = 1; i < 4; ++i) {
      const Translate& t = translates[static_cast<std::size_t>(c->vertex(i)->info())];
      const Vec3 p = place(t);
      const Real wi = s.radius[static_cast<std::size_t>(t.sphere)] * s.radius[static_cast<std::size_t>(t.sphere)];
      A.row(i - 1) = 2.0 * (p - p0).transpose();
      rhs[i - 1] = (p - p0).squaredNorm() - wi + w0;
    }
    const Vec3 centre = p0 + A.fullPivLu().solve(rhs);
    const Real reach2 = std::max((centre - p0).squaredNorm() - w0, 0.0) + r_max * r_max;
    const Real clearance = std::min((centre - (lo - Vec3::Constant(margin))).minCoeff(),
                                    ((hi + Vec3::Constant(margin)) - centre).minCoeff());
    if (!centre.allFinite() || clearance * clearance < reach2) return std::nullopt;
    for (int i = 0; i < 4; ++i) {
      const Translate& t = translates[static_cast<std::size_t>(c->vertex(i)->info())];
      const std::uint64_t code = static_cast<std::uint64_t>(t.sphere) * 4096 +
                                 static_cast<std::uint64_t>((t.offset[0] + 8) * 256 + (t.offset[1] + 8) * 16 + (t.offset[2] + 8));
      const auto [it, added] = image_of.try_emplace(code, static_cast<std::int32_t>(mesh.images.size()));
      if (added) {
        const auto& wr = wraps[static_cast<std::size_t>(t.sphere)];
        mesh.images.push_back(Image{t.sphere, {t.offset[0] - wr[0], t.offset[1] - wr[1], t.offset[2] - wr[2]}});
      }
      if (t.offset == std::array<std::int32_t, 3>{0, 0, 0}) is_vertex[static_cast<std::size_t>(t.sphere)] = 1;
      mesh.cell_vertices[k][static_cast<std::size_t>(i)] = it->second;
      const auto nb = c->neighbor(i);
      if (rt.is_infinite(nb)) return std::nullopt;
      std::array<std::int32_t, 3> base{};
      const auto found = kept.find(key_of(nb, base));
      if (found == kept.end()) return std::nullopt;
      mesh.cell_neighbours[k][static_cast<std::size_t>(i)] = found->second;
      for (int a = 0; a < 3; ++a)
        mesh.neighbour_shift[k][static_cast<std::size_t>(i)][static_cast<std::size_t>(a)] =
            static_cast<std::int8_t>(base[static_cast<std::size_t>(a)]);
    }
  }
  for (std::size_t i = 0; i < s.n(); ++i) {
    if (is_vertex[i]) ++mesh.n_sphere_vertices;
    else mesh.hidden_spheres.push_back(static_cast<std::int32_t>(i));
  }
  if (const std::string problem = mesh.check_invariants(s.n()); !problem.empty()) return std::nullopt;
  return mesh;
}

}  // namespace

PoreMesh triangulate_by_translates(const particles::Packing& given) {
  check_input(given);
  if (!given.all_periodic()) throw InputError("triangulation: the packing is not periodic along x, y and z");
  // A sheared cell's offset reduced to [-L_f/2, L_f/2): the same lattice, the fewest translates.
  particles::Packing reduced;
  if (given.sheared()) {
    reduced = given;
    const Real Lf = given.box.size()[given.shear_flow];
    reduced.shear_offset = given.shear_offset - Lf * std::floor(given.shear_offset / Lf + 0.5);
  }
  const particles::Packing& packing = given.sheared() ? reduced : given;
  const auto& s = packing.spheres;
  const Vec3 edge = packing.box.size();
  std::vector<Vec3> wrapped(s.n());
  std::vector<std::array<std::int32_t, 3>> wraps(s.n());
  // Along a sheared cell's gradient axis first: its translates also move along the flow axis.
  const bool sheared = packing.sheared();
  const int g = packing.shear_gradient;
  const std::array<int, 3> order = sheared ? std::array<int, 3>{g, (g + 1) % 3, (g + 2) % 3} : std::array<int, 3>{0, 1, 2};
  for (std::size_t i = 0; i < s.n(); ++i) {
    wrapped[i] = s.position[i];
    for (int a : order) {
      const Real k = std::floor((wrapped[i][a] - packing.box.lo[a]) / edge[a]);
      wraps[i][static_cast<std::size_t>(a)] = static_cast<std::int32_t>(k);
      wrapped[i][a] = wrapped[i][a] - k * edge[a];
      if (sheared && a == g) wrapped[i][packing.shear_flow] -= k * packing.shear_offset;
    }
  }
  const Real r_max = *std::max_element(s.radius.begin(), s.radius.end());
  Real margin = 4.0 * r_max;
  for (int attempt = 0; attempt < 6; ++attempt, margin *= 1.5) {
    if (margin > 4.0 * edge.maxCoeff()) break;
    if (std::optional<PoreMesh> mesh = triangulate_with_translates(packing, edge, wrapped, wraps, margin)) return *mesh;
  }
  throw PeriodicCoverError(fmt::format(
      "periodic triangulation: the {:g} x {:g} x {:g} m cell gave no consistent periodic mesh from its translates "
      "(an ordered array whose translates round differently, or too few spheres); a cubic cell uses CGAL's exact "
      "periodic triangulation instead", edge.x(), edge.y(), edge.z()));
}

namespace {

}  // namespace

PoreMesh triangulate(const particles::Packing& packing, const TriangulationParams& params) {
  params.validate();
  check_input(packing);
  if (packing.any_periodic() && !packing.all_periodic())
    throw InputError("triangulation: the packing is periodic along some axes only; the pore mesh is either "
                     "walled (no periodic axis) or periodic along all three");
  if (packing.sheared()) return triangulate_by_translates(packing);  // (CGAL's periodic cells are cubes)
  if (packing.all_periodic()) {
    // A cube with radii below 1/8 of the edge: CGAL's periodic triangulation (exact on
    // translates, so ordered arrays too); otherwise the translates in a regular triangulation.
    const Vec3 e = packing.box.size();
    const Real r_max = *std::max_element(packing.spheres.radius.begin(), packing.spheres.radius.end());
    const bool cube = std::abs(e.y() - e.x()) <= 1e-12 * e.x() && std::abs(e.z() - e.x()) <= 1e-12 * e.x();
    if (cube && r_max < e.x() / 8) {
      try {
        return triangulate_periodic(packing);
      } catch (const PeriodicCoverError&) {
        return triangulate_by_translates(packing);
      }
    }
    return triangulate_by_translates(packing);
  }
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
