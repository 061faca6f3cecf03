#include "particles/packing.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace p2f;
using namespace p2f::particles;

namespace {

constexpr double pi = 3.14159265358979323846;

Box unit_box() { return Box{Vec3::Zero(), Vec3::Ones()}; }

}  // namespace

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
