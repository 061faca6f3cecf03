#include "particles/packing.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace p2f;
using namespace p2f::particles;

namespace {

constexpr double pi = 3.14159265358979323846;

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

}  // namespace

TEST_CASE("particles: a sphere inside the box keeps its whole volume", "[particles]") {
  CHECK(sphere_volume_in_box(Vec3(0.5, 0.5, 0.5), 0.2, unit_box()) ==
        Approx(4.0 / 3.0 * pi * 0.008).epsilon(1e-14));
}

TEST_CASE("particles: spheres centred on a face, an edge and a corner keep 1/2, 1/4 and 1/8",
          "[particles]") {
  const double r = 0.3, full = 4.0 / 3.0 * pi * r * r * r;
  // Tolerance 1e-10: the edge and corner cases go through the adaptive quadrature.
  CHECK(sphere_volume_in_box(Vec3(0.5, 0.5, 0.0), r, unit_box()) == Approx(full / 2).epsilon(1e-12));
  CHECK(sphere_volume_in_box(Vec3(0.5, 0.0, 0.0), r, unit_box()) == Approx(full / 4).epsilon(1e-10));
  CHECK(sphere_volume_in_box(Vec3(0.0, 1.0, 0.0), r, unit_box()) == Approx(full / 8).epsilon(1e-10));
}

TEST_CASE("particles: a sphere cut by one wall loses exactly its cap", "[particles]") {
  const double r = 0.2, h = 0.05;  // centre 0.05 inside the x = 0 wall
  const double cap_height = r - h;
  const double cap = pi * cap_height * cap_height * (3 * r - cap_height) / 3;
  CHECK(sphere_volume_in_box(Vec3(h, 0.5, 0.5), r, unit_box()) ==
        Approx(4.0 / 3.0 * pi * r * r * r - cap).epsilon(1e-13));
}

TEST_CASE("particles: a sphere across an edge matches an independent grid estimate", "[particles]") {
  const Vec3 c(0.07, 0.95, 0.4);
  const double r = 0.12;
  const double exact = sphere_volume_in_box(c, r, unit_box());
  // Grid estimate error ~ 3/m relative to the sphere volume's surface layer: 5e-3 is safe.
  CHECK(exact == Approx(brute_force_volume(c, r, unit_box(), 300)).epsilon(5e-3));
}

TEST_CASE("particles: a sphere enclosing the box keeps the box volume and one outside none",
          "[particles]") {
  CHECK(sphere_volume_in_box(Vec3(0.5, 0.5, 0.5), 2.0, unit_box()) == Approx(1.0).epsilon(1e-10));
  CHECK(sphere_volume_in_box(Vec3(-0.5, 0.5, 0.5), 0.3, unit_box()) == 0.0);
}

TEST_CASE("particles: porosity counts only the solid inside the box", "[particles]") {
  Packing p;
  p.box = unit_box();
  p.spheres.add(Vec3(0.5, 0.5, 0.5), 0.25);
  p.spheres.add(Vec3(0.0, 0.0, 0.0), 0.25);  // corner: 1/8 inside
  const double v = 4.0 / 3.0 * pi * std::pow(0.25, 3);
  CHECK(porosity(p) == Approx(1.0 - v * (1.0 + 0.125)).epsilon(1e-10));
}

TEST_CASE("particles: d10 and the specific surface of a known mixture", "[particles]") {
  ParticleSet s;
  // 9 spheres of d = 1 and 1 of d = 3: mass fractions 9/36 and 27/36.
  for (int i = 0; i < 9; ++i) s.add(Vec3::Zero(), 0.5);
  s.add(Vec3::Zero(), 1.5);
  CHECK(mass_quantile_diameter(s, 0.10) == 1.0);
  CHECK(mass_quantile_diameter(s, 0.50) == 3.0);
  // S_v = sum 4 pi r^2 / sum 4/3 pi r^3 = 3 (9 * 0.25 + 2.25) / (9 * 0.125 + 3.375)
  CHECK(specific_surface(s) == Approx(3.0 * (9 * 0.25 + 2.25) / (9 * 0.125 + 3.375)));
}
