#include "geometry/measures.hpp"
#include "pfv/detail/throat.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace p2f;
using namespace p2f::pfv;

namespace {

constexpr double pi = 3.14159265358979323846;

/// Solid angle by Girard's theorem (spherical excess of the dihedral angles), independent of
/// the Van Oosterom-Strackee formula used by the code.
double girard_solid_angle(const Vec3& o, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 A = (a - o).normalized(), B = (b - o).normalized(), C = (c - o).normalized();
  auto dihedral = [](const Vec3& edge, const Vec3& u, const Vec3& v) {
    const Vec3 pu = (u - u.dot(edge) * edge).normalized(), pv = (v - v.dot(edge) * edge).normalized();
    return std::acos(std::clamp(pu.dot(pv), -1.0, 1.0));
  };
  return dihedral(A, B, C) + dihedral(B, A, C) + dihedral(C, A, B) - pi;
}

}  // namespace

TEST_CASE("pfv: a symmetric throat between three equal spheres matches its formula", "[pfv]") {
  // Three spheres of radius R at the corners of an equilateral triangle of side s in z = 0;
  // power centres on the axis at z = -h and z = +h.
  const double s = 1.0, R = 0.4, h = 0.3;
  particles::ParticleSet sp;
  const Vec3 A(0, 0, 0), B(s, 0, 0), C(0.5 * s, std::sqrt(3.0) / 2 * s, 0);
  sp.add(A, R);
  sp.add(B, R);
  sp.add(C, R);
  const Vec3 centroid = (A + B + C) / 3.0;
  const Vec3 pa = centroid - Vec3(0, 0, h), pb = centroid + Vec3(0, 0, h);
  FlowParams flow;
  flow.viscosity = 2e-3;
  const Box box{Vec3::Constant(-10), Vec3::Constant(10)};
  const Throat t = detail::compute_throat({0, 1, 2}, pa, pb, sp, box, flow);

  const double area = std::sqrt(3.0) / 4 * s * s;
  // Each corner holds a 60-degree sector of a great disc (R < triangle height, no overlap).
  const double fluid_area = area - 3 * (pi / 3) / 2 * R * R;
  const double omega = girard_solid_angle(A, B, C, pa);  // same at every corner, both sides
  const double pore_volume = area * 2 * h / 3 - 3 * 2 * omega * R * R * R / 3;
  const double wetted = 3 * 2 * omega * R * R;
  const double rh = pore_volume / wetted, L = 2 * h;
  CHECK(t.fluid_area == Approx(fluid_area).epsilon(1e-13));
  CHECK(t.length == Approx(L).epsilon(1e-14));
  CHECK(t.hydraulic_radius == Approx(rh).epsilon(1e-12));
  CHECK(t.conductance == Approx(fluid_area * rh * rh / (2 * 2e-3 * L)).epsilon(1e-12));
  CHECK(t.n_wall_vertices == 0);
}

TEST_CASE("pfv: a throat against a wall is the strip between two spheres and the wall", "[pfv]") {
  // Two spheres at height 1 above the wall z = 0; facet (A, B, wall) is the rectangle
  // A B B' A' in the plane y = 0.
  particles::ParticleSet sp;
  const double R = 0.3;
  sp.add(Vec3(0, 0, 1), R);
  sp.add(Vec3(2, 0, 1), R);
  const Box box{Vec3(-5, -5, 0), Vec3(5, 5, 5)};
  const Vec3 pa(1, -0.5, 0.5), pb(1, 0.5, 0.5);
  FlowParams flow;
  flow.wall_radius_correction = false;
  const Throat t = detail::compute_throat({0, 1, triangulation::wall_vertex(triangulation::z_min)}, pa, pb, sp,
                                          box, flow);
  // Rectangle 2 x 1 minus two quarter discs (right angles at A and B).
  CHECK(t.fluid_area == Approx(2.0 - 2 * (pi / 4) * R * R).epsilon(1e-13));
  CHECK(t.n_wall_vertices == 1);
  CHECK(t.length == Approx(1.0));
  // Bipyramid over the rectangle with apex heights 0.5 on both sides; the wall adds no wetted
  // surface; each sphere corner sees the cone (to B or A, down to the wall, to the apex).
  const double omega = girard_solid_angle(Vec3(0, 0, 1), Vec3(2, 0, 1), Vec3(0, 0, 0), pa);
  const double pore = 2.0 * 1.0 / 3 - 2 * 2 * omega * R * R * R / 3;
  const double rh = pore / (2 * 2 * omega * R * R);
  CHECK(t.hydraulic_radius == Approx(rh).epsilon(1e-12));
  flow.wall_radius_correction = true;
  const Throat c = detail::compute_throat({0, 1, triangulation::wall_vertex(triangulation::z_min)}, pa, pb, sp,
                                          box, flow);
  CHECK(c.hydraulic_radius == Approx(rh * std::pow(2.0, -0.25)).epsilon(1e-12));
}

TEST_CASE("pfv: a throat closed by overlapping discs has zero conductance, not NaN", "[pfv]") {
  particles::ParticleSet sp;
  sp.add(Vec3(0, 0, 0), 0.9);
  sp.add(Vec3(1, 0, 0), 0.9);
  sp.add(Vec3(0.5, 0.8, 0), 0.9);
  const Box box{Vec3::Constant(-10), Vec3::Constant(10)};
  const Throat t = detail::compute_throat({0, 1, 2}, Vec3(0.5, 0.3, -0.2), Vec3(0.5, 0.3, 0.2), sp, box, FlowParams{});
  CHECK(t.conductance == 0.0);
  CHECK(std::isfinite(t.fluid_area));
}

TEST_CASE("pfv: a disc crossing the opposite edge of the facet is cut there, not taken as a sector",
          "[pfv]") {
  // Sphere 0 reaches past edge (1, 2); spheres 1 and 2 stay inside their sectors.
  particles::ParticleSet sp;
  const Vec3 A(0, 0, 0), B(1, 0, 0), C(0.3, 0.5, 0);
  sp.add(A, 0.62);
  sp.add(B, 0.1);
  sp.add(C, 0.1);
  const std::vector<Vec3> tri{A, B, C};
  const double exact = geometry::triangle_area_vector(A, B, C).norm() - geometry::disc_polygon_area(A, 0.62, tri) -
                       geometry::disc_polygon_area(B, 0.1, tri) - geometry::disc_polygon_area(C, 0.1, tri);
  const double sector_only = geometry::triangle_area_vector(A, B, C).norm() -
                             0.5 * 0.62 * 0.62 * geometry::interior_angle(A, B, C);
  REQUIRE(geometry::disc_polygon_area(A, 0.62, tri) < 0.5 * 0.62 * 0.62 * geometry::interior_angle(A, B, C));
  const Box box{Vec3::Constant(-10), Vec3::Constant(10)};
  const Throat t = detail::compute_throat({0, 1, 2}, Vec3(0.4, 0.2, -0.5), Vec3(0.4, 0.2, 0.5), sp, box, FlowParams{});
  CHECK(t.fluid_area == Approx(exact).epsilon(1e-13));
  CHECK(t.fluid_area != Approx(sector_only - 0.5 * 0.01 * (geometry::interior_angle(B, A, C) + geometry::interior_angle(C, A, B))));
}
