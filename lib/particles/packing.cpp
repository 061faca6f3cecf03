#include "particles/packing.hpp"

#include "geometry/measures.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace p2f::particles {

Box measure_box(const Packing& packing) {
  Box box = packing.box;
  const auto& r = packing.spheres.radius;
  const Real margin = r.empty() ? 0.0 : *std::max_element(r.begin(), r.end());
  for (int a = 0; a < 3; ++a)
    if (packing.periodic[static_cast<std::size_t>(a)]) {
      box.lo[a] -= margin;
      box.hi[a] += margin;
    }
  return box;
}

Real porosity(const Packing& packing) {
  Real solid = 0.0;
  const auto& s = packing.spheres;
  const Box box = measure_box(packing);
  for (std::size_t i = 0; i < s.n(); ++i)
    solid += geometry::sphere_volume_in_box(s.position[i], s.radius[i], box);
  return 1.0 - solid / packing.box.volume();
}

Real mass_quantile_diameter(const ParticleSet& spheres, Real p) {
  if (spheres.empty()) return 0.0;
  std::vector<Real> r = spheres.radius;
  std::sort(r.begin(), r.end());
  Real total = 0.0;
  for (Real x : r) total += x * x * x;
  Real cumulative = 0.0;
  for (Real x : r) {
    cumulative += x * x * x;
    if (cumulative >= p * total) return 2.0 * x;
  }
  return 2.0 * r.back();
}

Real specific_surface(const ParticleSet& spheres) {
  Real surface = 0.0, volume = 0.0;
  for (Real r : spheres.radius) {
    surface += 4.0 * geometry::pi * r * r;
    volume += sphere_volume(r);
  }
  return volume > 0 ? surface / volume : 0.0;
}

}  // namespace p2f::particles
