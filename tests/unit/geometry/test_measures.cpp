#include "geometry/measures.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

using namespace p2f;
using namespace p2f::geometry;

namespace {

Box unit_box() { return Box{Vec3::Zero(), Vec3::Ones()}; }

/// Midpoint rule on an m^3 grid over the sphere's bounding cube: an independent estimate whose
/// error is of order (surface cells / total cells), about 1e-3 for m = 300.
double brute_force_volume(const Vec3& c, double r, const Box& box, int m) {
  const double h = 2 * r / m;
  long inside = 0;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < m; ++k) {
        const Vec3 p = c + Vec3(-r + (i + 0.5) * h, -r + (j + 0.5) * h, -r + (k + 0.5) * h);
        if ((p - c).squaredNorm() <= r * r && (p.array() >= box.lo.array()).all() &&
            (p.array() <= box.hi.array()).all())
          ++inside;
      }
  return static_cast<double>(inside) * h * h * h;
}

/// Fraction of a fine uniform (theta, z) grid on the sphere surface inside the box: an
/// independent estimate of the in-box area (error ~ 1/m).
double brute_force_area(const Vec3& c, double r, const Box& box, int m) {
  long inside = 0;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      const double z = -r + (i + 0.5) * 2 * r / m, phi = (j + 0.5) * 2 * pi / m;
      const double rho = std::sqrt(r * r - z * z);
      const Vec3 p = c + Vec3(rho * std::cos(phi), rho * std::sin(phi), z);
      if ((p.array() >= box.lo.array()).all() && (p.array() <= box.hi.array()).all()) ++inside;
    }
  return 4 * pi * r * r * static_cast<double>(inside) / (static_cast<double>(m) * m);
}

}  // namespace

TEST_CASE("geometry: a sphere inside the box keeps its whole volume", "[geometry]") {
  CHECK(sphere_volume_in_box(Vec3(0.5, 0.5, 0.5), 0.2, unit_box()) ==
        Approx(4.0 / 3.0 * pi * 0.008).epsilon(1e-14));
}

TEST_CASE("geometry: spheres centred on a face, an edge and a corner keep 1/2, 1/4 and 1/8",
          "[geometry]") {
  const double r = 0.3, full = 4.0 / 3.0 * pi * r * r * r;
  // Tolerance 1e-10: the edge and corner cases go through the adaptive quadrature.
  CHECK(sphere_volume_in_box(Vec3(0.5, 0.5, 0.0), r, unit_box()) == Approx(full / 2).epsilon(1e-12));
  CHECK(sphere_volume_in_box(Vec3(0.5, 0.0, 0.0), r, unit_box()) == Approx(full / 4).epsilon(1e-10));
  CHECK(sphere_volume_in_box(Vec3(0.0, 1.0, 0.0), r, unit_box()) == Approx(full / 8).epsilon(1e-10));
}

TEST_CASE("geometry: a sphere cut by one wall loses exactly its cap", "[geometry]") {
  const double r = 0.2, h = 0.05;  // centre 0.05 inside the x = 0 wall
  const double cap_height = r - h;
  const double cap = pi * cap_height * cap_height * (3 * r - cap_height) / 3;
  CHECK(sphere_volume_in_box(Vec3(h, 0.5, 0.5), r, unit_box()) ==
        Approx(4.0 / 3.0 * pi * r * r * r - cap).epsilon(1e-13));
}

TEST_CASE("geometry: a sphere across an edge matches an independent grid estimate", "[geometry]") {
  const Vec3 c(0.07, 0.95, 0.4);
  const double r = 0.12;
  const double exact = sphere_volume_in_box(c, r, unit_box());
  // Grid estimate error ~ 3/m relative to the sphere volume's surface layer: 5e-3 is safe.
  CHECK(exact == Approx(brute_force_volume(c, r, unit_box(), 300)).epsilon(5e-3));
}

TEST_CASE("geometry: a sphere enclosing the box keeps the box volume and one outside none",
          "[geometry]") {
  CHECK(sphere_volume_in_box(Vec3(0.5, 0.5, 0.5), 2.0, unit_box()) == Approx(1.0).epsilon(1e-10));
  CHECK(sphere_volume_in_box(Vec3(-0.5, 0.5, 0.5), 0.3, unit_box()) == 0.0);
}

TEST_CASE("geometry: sphere areas on a face, an edge and a corner are 1/2, 1/4 and 1/8",
          "[geometry]") {
  const double r = 0.3, full = 4 * pi * r * r;
  CHECK(sphere_area_in_box(Vec3(0.5, 0.5, 0.5), r, unit_box()) == Approx(full).epsilon(1e-14));
  CHECK(sphere_area_in_box(Vec3(0.5, 0.5, 1.0), r, unit_box()) == Approx(full / 2).epsilon(1e-13));
  CHECK(sphere_area_in_box(Vec3(0.0, 0.5, 1.0), r, unit_box()) == Approx(full / 4).epsilon(1e-9));
  CHECK(sphere_area_in_box(Vec3(1.0, 0.0, 1.0), r, unit_box()) == Approx(full / 8).epsilon(1e-9));
}

TEST_CASE("geometry: a zone cut by one wall has Archimedes' area 2 pi r h", "[geometry]") {
  const double r = 0.2;
  CHECK(sphere_area_in_box(Vec3(0.5, 0.05, 0.5), r, unit_box()) ==
        Approx(2 * pi * r * (0.05 + r)).epsilon(1e-14));
}

TEST_CASE("geometry: an asymmetric edge and corner area matches an independent estimate",
          "[geometry]") {
  for (const Vec3& c : {Vec3(0.07, 0.95, 0.4), Vec3(0.03, 0.96, 0.08)}) {
    const double r = 0.12;
    // Grid estimate error ~ 1/m: 5e-3 for m = 2000.
    CHECK(sphere_area_in_box(c, r, unit_box()) == Approx(brute_force_area(c, r, unit_box(), 2000)).epsilon(5e-3));
  }
}

TEST_CASE("geometry: solid angles of an octant, a flat cone and a regular tetrahedron",
          "[geometry]") {
  const Vec3 o = Vec3::Zero();
  CHECK(solid_angle(o, Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()) == Approx(pi / 2).epsilon(1e-15));
  CHECK(solid_angle(o, Vec3::UnitX(), Vec3::UnitY(), Vec3(1, 1, 0)) == Approx(0.0).margin(1e-15));
  // Regular tetrahedron: Omega = arccos(23/27) at each vertex.
  const Vec3 a(1, 1, 1), b(1, -1, -1), c(-1, 1, -1), d(-1, -1, 1);
  CHECK(solid_angle(a, b, c, d) == Approx(std::acos(23.0 / 27.0)).epsilon(1e-14));
  // A cone wider than a hemisphere: the four solid angles of a tetrahedron sum to less than 2 pi
  // but the corner of an obtuse cone exceeds pi.
  CHECK(solid_angle(o, Vec3(1, 0, -0.01), Vec3(-0.5, 0.866, -0.01), Vec3(-0.5, -0.866, -0.01)) > pi);
  CHECK(solid_angle_with_direction(o, Vec3::UnitX(), Vec3::UnitY(), Vec3(0, 0, 5)) == Approx(pi / 2));
}

TEST_CASE("geometry: tetrahedron volume, triangle area vector and interior angle", "[geometry]") {
  CHECK(tetrahedron_volume(Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()) == Approx(1.0 / 6));
  CHECK(triangle_area_vector(Vec3::Zero(), Vec3(2, 0, 0), Vec3(0, 3, 0)).isApprox(Vec3(0, 0, 3)));
  CHECK(interior_angle(Vec3::Zero(), Vec3::UnitX(), Vec3(1, 1, 0)) == Approx(pi / 4));
}

TEST_CASE("geometry: disc-polygon intersection against closed forms", "[geometry]") {
  const std::vector<Vec3> square{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  // Disc inside: pi r^2; centred on a corner: a quarter; on an edge: a half.
  CHECK(disc_polygon_area(Vec3(0.5, 0.5, 0), 0.2, square) == Approx(pi * 0.04).epsilon(1e-14));
  CHECK(disc_polygon_area(Vec3(0, 0, 0), 0.3, square) == Approx(pi * 0.09 / 4).epsilon(1e-14));
  CHECK(disc_polygon_area(Vec3(0.5, 0, 0), 0.3, square) == Approx(pi * 0.09 / 2).epsilon(1e-14));
  // Disc larger than the square: the square's area.
  CHECK(disc_polygon_area(Vec3(0.5, 0.5, 0), 2.0, square) == Approx(1.0).epsilon(1e-14));
  // Disc at a corner crossing the opposite edges: quarter disc minus two segments + overlap,
  // r = 1.2 at (0,0) in the unit square: area = integral_0^1 min(1, sqrt(r^2 - x^2)) dx.
  const double r = 1.2, xs = std::sqrt(r * r - 1.0);
  const auto F = [r](double x) { return 0.5 * (x * std::sqrt(r * r - x * x) + r * r * std::asin(x / r)); };
  CHECK(disc_polygon_area(Vec3(0, 0, 0), r, square) == Approx(xs + F(1.0) - F(xs)).epsilon(1e-13));
}

TEST_CASE("geometry: a disc in a tilted triangle equals its sector when it stays inside",
          "[geometry]") {
  const Vec3 a(0, 0, 0), b(1, 0, 1), c(0, 1, 1);
  const std::vector<Vec3> tri{a, b, c};
  const double theta = interior_angle(a, b, c);
  CHECK(disc_polygon_area(a, 0.3, tri) == Approx(0.5 * theta * 0.09).epsilon(1e-13));
}

TEST_CASE("geometry: the power centre has equal power to four weighted points", "[geometry]") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int t = 0; t < 100; ++t) {
    Vec3 p[4];
    double w[4];
    for (int k = 0; k < 4; ++k) {
      p[k] = Vec3(u(rng), u(rng), u(rng));
      w[k] = 0.1 * (u(rng) + 1);
    }
    const auto x = power_centre(p[0], w[0], p[1], w[1], p[2], w[2], p[3], w[3]);
    REQUIRE(x);
    const double pow0 = (*x - p[0]).squaredNorm() - w[0];
    for (int k = 1; k < 4; ++k) CHECK((*x - p[k]).squaredNorm() - w[k] == Approx(pow0).margin(1e-9));
  }
  CHECK_FALSE(power_centre(Vec3(0, 0, 0), 0, Vec3(1, 0, 0), 0, Vec3(0, 1, 0), 0, Vec3(1, 1, 0), 0));
}
