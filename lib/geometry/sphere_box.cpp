#include "geometry/measures.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace p2f::geometry {

namespace {

/// Primitive of sqrt(r^2 - x^2) on [-r, r].
///
/// Here and below r^2 - x^2 is computed as (r - x)(r + x): exactly 0 at x = +-r and without
/// cancellation near it. Written r * r - x * x, a compiler that contracts it into a fused
/// multiply-add (clang with -march=native) leaves the rounding error of r * r, and sqrt turns
/// that 1e-17 into 1e-9: noise the adaptive quadrature below could never converge on (it then
/// recursed to its full depth of 40 on both halves: a sphere centred on an edge took minutes).
Real half_chord_primitive(Real x, Real r) {
  const Real xc = std::clamp(x, -r, r);
  const Real s = std::sqrt(std::max((r - xc) * (r + xc), 0.0));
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
    const Real x = std::sqrt((r - y) * (r + y));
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
    const Real s = std::sqrt(std::max((r - m) * (r + m), 0.0));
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


/// How a sphere (relative to its centre) meets the box: which axes' walls cut it.
struct BoxCut {
  Vec3 lo, hi;            ///< Box corners relative to the sphere centre.
  std::array<bool, 3> cut{};
  int n_cut = 0;
  bool outside = false;
};

BoxCut classify(const Vec3& c, Real r, const Box& box) {
  BoxCut k{box.lo - c, box.hi - c};
  for (int d = 0; d < 3; ++d) {
    if (k.hi[d] <= -r || k.lo[d] >= r) k.outside = true;
    k.cut[d] = k.lo[d] > -r || k.hi[d] < r;
    k.n_cut += k.cut[d] ? 1 : 0;
  }
  return k;
}

/// Integrates section(z, rho) over the sphere's extent inside the box along a cut axis d,
/// splitting at the levels where the section circle (radius rho) passes a wall or a corner of
/// the section rectangle, between which the integrand is smooth.
template <class Section>
Real integrate_sections(const BoxCut& k, Real r, Real scale, const Section& section) {
  const int d = k.cut[2] ? 2 : (k.cut[1] ? 1 : 0);
  const int e = (d + 1) % 3, g = (d + 2) % 3;
  const Real a = std::max(k.lo[d], -r), b = std::min(k.hi[d], r);
  std::vector<Real> levels{a, b};
  auto add_level = [&](Real rho2) {
    const Real z2 = r * r - rho2;
    if (z2 <= 0) return;
    for (Real z : {-std::sqrt(z2), std::sqrt(z2)})
      if (z > a && z < b) levels.push_back(z);
  };
  for (Real u : {k.lo[e], k.hi[e]}) {
    add_level(u * u);
    for (Real v : {k.lo[g], k.hi[g]}) add_level(u * u + v * v);
  }
  for (Real v : {k.lo[g], k.hi[g]}) add_level(v * v);
  std::sort(levels.begin(), levels.end());
  auto f = [&](Real z) {
    const Real rho = std::sqrt(std::max((r - z) * (r + z), 0.0));
    return section(rho, k.lo[e], k.hi[e], k.lo[g], k.hi[g]);
  };
  const Real tol = 1e-13 * scale;
  Real total = 0.0;
  for (std::size_t m = 0; m + 1 < levels.size(); ++m) {
    if (levels[m + 1] <= levels[m]) continue;
    total += adaptive_gauss(f, levels[m], levels[m + 1], gauss7(f, levels[m], levels[m + 1]), tol, 40);
  }
  return total;
}

/// Angle [rad] of the circle of radius rho centred at the origin that lies inside the
/// rectangle [x0, x1] x [y0, y1].
Real arc_in_rectangle(Real rho, Real x0, Real x1, Real y0, Real y1) {
  if (rho <= 0) return (x0 <= 0 && 0 <= x1 && y0 <= 0 && 0 <= y1) ? 2 * pi : 0.0;
  std::vector<Real> angles{-pi, pi};
  auto crossings = [&](Real line, bool vertical) {
    if (std::abs(line) >= rho) return;
    const Real t = std::acos(line / rho);  // angle from the axis to the crossing point
    if (vertical) {
      angles.push_back(t);
      angles.push_back(-t);
    } else {
      const Real s = std::asin(line / rho);
      angles.push_back(s);
      angles.push_back(s >= 0 ? pi - s : -pi - s);
    }
  };
  crossings(x0, true);
  crossings(x1, true);
  crossings(y0, false);
  crossings(y1, false);
  std::sort(angles.begin(), angles.end());
  Real inside = 0.0;
  for (std::size_t m = 0; m + 1 < angles.size(); ++m) {
    const Real mid = 0.5 * (angles[m] + angles[m + 1]);
    const Real x = rho * std::cos(mid), y = rho * std::sin(mid);
    if (x >= x0 && x <= x1 && y >= y0 && y <= y1) inside += angles[m + 1] - angles[m];
  }
  return inside;
}

}  // namespace

Real sphere_volume_in_box(const Vec3& c, Real r, const Box& box) {
  if (r <= 0) return 0.0;
  const BoxCut k = classify(c, r, box);
  if (k.outside) return 0.0;
  if (k.n_cut == 0) return ball_volume(r);
  if (k.n_cut == 1) {  // cut by one or two parallel planes: integrate pi (r^2 - x^2)
    const int d = k.cut[0] ? 0 : (k.cut[1] ? 1 : 2);
    const Real a = std::max(k.lo[d], -r), b = std::min(k.hi[d], r);
    auto prim = [r](Real x) { return pi * (r * r * x - x * x * x / 3.0); };
    return prim(b) - prim(a);
  }
  return integrate_sections(k, r, ball_volume(r), disc_rectangle_area);
}

Real sphere_area_in_box(const Vec3& c, Real r, const Box& box) {
  if (r <= 0) return 0.0;
  const BoxCut k = classify(c, r, box);
  if (k.outside) return 0.0;
  if (k.n_cut == 0) return 4 * pi * r * r;
  if (k.n_cut == 1) {  // Archimedes: a zone of height h has area 2 pi r h
    const int d = k.cut[0] ? 0 : (k.cut[1] ? 1 : 2);
    return 2 * pi * r * (std::min(k.hi[d], r) - std::max(k.lo[d], -r));
  }
  // dA = r dphi dz on the sphere: integrate r times the in-box arc angle of each section.
  auto arc = [r](Real rho, Real x0, Real x1, Real y0, Real y1) {
    return r * arc_in_rectangle(rho, x0, x1, y0, y1);
  };
  return integrate_sections(k, r, 4 * pi * r * r, arc);
}

}  // namespace p2f::geometry
