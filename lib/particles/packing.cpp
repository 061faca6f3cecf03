#include "particles/packing.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace p2f::particles {

namespace {

constexpr Real pi = 3.14159265358979323846;

/// Primitive of sqrt(r^2 - x^2) on [-r, r].
Real half_chord_primitive(Real x, Real r) {
  const Real xc = std::clamp(x, -r, r);
  const Real s = std::sqrt(std::max(r * r - xc * xc, 0.0));
  return 0.5 * (xc * s + r * r * std::asin(xc / r));
}

/// Exact area of the disc of radius r centred at the origin intersected with the rectangle
/// [x0, x1] x [y0, y1]. The chord length at abscissa X is min(y1, s) - max(y0, -s) with
/// s = sqrt(r^2 - X^2); between the breakpoints where s crosses |y0| or |y1| each bound is
/// either constant or +-s, which integrate in closed form.
Real disc_rectangle_area(Real r, Real x0, Real x1, Real y0, Real y1) {
  const Real a = std::max(x0, -r), b = std::min(x1, r);
  if (a >= b || y0 >= r || y1 <= -r) return 0.0;
  // Breakpoints: the ends and where the circle crosses y = y0 or y = y1 (at most 6, sorted by
  // insertion to keep this allocation-free).
  std::array<Real, 6> cuts{a, b, 0, 0, 0, 0};
  std::size_t n = 2;
  for (Real y : {y0, y1}) {
    if (std::abs(y) >= r) continue;
    const Real x = std::sqrt(r * r - y * y);
    for (Real c : {-x, x}) {
      if (!(c > a && c < b)) continue;
      std::size_t k = n++;
      for (; k > 0 && cuts[k - 1] > c; --k) cuts[k] = cuts[k - 1];
      cuts[k] = c;
    }
  }
  // cuts[0..n) is sorted: a is smallest; b was placed at index 1 and shifted right as needed.
  Real area = 0.0;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const Real u = cuts[k], v = cuts[k + 1];
    if (v <= u) continue;
    const Real m = 0.5 * (u + v);
    const Real s = std::sqrt(std::max(r * r - m * m, 0.0));
    const Real top_mid = std::min(y1, s), bottom_mid = std::max(y0, -s);
    if (top_mid <= bottom_mid) continue;
    const Real circle = half_chord_primitive(v, r) - half_chord_primitive(u, r);
    const Real top = (y1 < s) ? y1 * (v - u) : circle;
    const Real bottom = (y0 > -s) ? y0 * (v - u) : -circle;
    area += top - bottom;
  }
  return area;
}

/// 7-point Gauss-Legendre on [a, b].
template <class F>
Real gauss7(const F& f, Real a, Real b) {
  static constexpr std::array<Real, 7> x{0.0, 0.4058451513773972, -0.4058451513773972,
                                         0.7415311855993945, -0.7415311855993945,
                                         0.9491079123427585, -0.9491079123427585};
  static constexpr std::array<Real, 7> w{0.4179591836734694, 0.3818300505051189,
                                         0.3818300505051189, 0.2797053914892766,
                                         0.2797053914892766, 0.1294849661688697,
                                         0.1294849661688697};
  const Real h = 0.5 * (b - a), c = 0.5 * (a + b);
  Real s = 0.0;
  for (int i = 0; i < 7; ++i) s += w[i] * f(c + h * x[i]);
  return s * h;
}

template <class F>
Real adaptive_gauss(const F& f, Real a, Real b, Real whole, Real tol, int depth) {
  const Real m = 0.5 * (a + b);
  const Real left = gauss7(f, a, m), right = gauss7(f, m, b);
  if (depth <= 0 || std::abs(left + right - whole) <= tol) return left + right;
  return adaptive_gauss(f, a, m, left, 0.5 * tol, depth - 1) +
         adaptive_gauss(f, m, b, right, 0.5 * tol, depth - 1);
}

}  // namespace

Real sphere_volume_in_box(const Vec3& c, Real r, const Box& box) {
  if (r <= 0) return 0.0;
  const Vec3 lo = box.lo - c, hi = box.hi - c;  // box relative to the centre
  std::array<bool, 3> cut{};
  int n_cut = 0;
  for (int d = 0; d < 3; ++d) {
    if (hi[d] <= -r || lo[d] >= r) return 0.0;
    cut[d] = lo[d] > -r || hi[d] < r;
    n_cut += cut[d] ? 1 : 0;
  }
  if (n_cut == 0) return sphere_volume(r);
  if (n_cut == 1) {  // sphere cut by one or two parallel planes: integrate pi (r^2 - x^2)
    const int d = cut[0] ? 0 : (cut[1] ? 1 : 2);
    const Real a = std::max(lo[d], -r), b = std::min(hi[d], r);
    auto prim = [r](Real x) { return pi * (r * r * x - x * x * x / 3.0); };
    return prim(b) - prim(a);
  }
  // Integrate the exact section area along an axis that is cut, splitting at the levels where
  // the section's circle passes a wall or a corner of the rectangle (the integrand is smooth
  // between them).
  const int d = cut[2] ? 2 : (cut[1] ? 1 : 0);
  const int e = (d + 1) % 3, g = (d + 2) % 3;
  const Real a = std::max(lo[d], -r), b = std::min(hi[d], r);
  std::vector<Real> levels{a, b};
  auto add_level = [&](Real rho2) {
    const Real z2 = r * r - rho2;
    if (z2 <= 0) return;
    for (Real z : {-std::sqrt(z2), std::sqrt(z2)})
      if (z > a && z < b) levels.push_back(z);
  };
  for (Real u : {lo[e], hi[e]}) {
    add_level(u * u);
    for (Real v : {lo[g], hi[g]}) add_level(u * u + v * v);
  }
  for (Real v : {lo[g], hi[g]}) add_level(v * v);
  std::sort(levels.begin(), levels.end());
  auto section = [&](Real z) {
    const Real rho = std::sqrt(std::max(r * r - z * z, 0.0));
    return disc_rectangle_area(rho, lo[e], hi[e], lo[g], hi[g]);
  };
  const Real tol = 1e-13 * sphere_volume(r);
  Real v = 0.0;
  for (std::size_t k = 0; k + 1 < levels.size(); ++k) {
    if (levels[k + 1] <= levels[k]) continue;
    v += adaptive_gauss(section, levels[k], levels[k + 1], gauss7(section, levels[k], levels[k + 1]),
                        tol, 30);
  }
  return v;
}

Real porosity(const Packing& packing) {
  Real solid = 0.0;
  const auto& s = packing.spheres;
  for (std::size_t i = 0; i < s.n(); ++i)
    solid += sphere_volume_in_box(s.position[i], s.radius[i], packing.box);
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
    surface += 4.0 * pi * r * r;
    volume += sphere_volume(r);
  }
  return volume > 0 ? surface / volume : 0.0;
}

}  // namespace p2f::particles
