#include "particles/psd.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace p2f::particles {

namespace {

/// Mean of d^3 for d uniform in [a, b] [m^3].
Real mean_cube_uniform(Real a, Real b) {
  if (b <= a) return a * a * a;
  return (std::pow(b, 4) - std::pow(a, 4)) / (4.0 * (b - a));
}

/// Appends `count` diameters stratified over [a, b]: one uniform draw in each of `count` equal
/// sub-intervals, so the sample's mass is close to its expectation even for small counts.
void append_stratified(std::vector<Real>& out, std::size_t count, Real a, Real b,
                       std::mt19937_64& rng) {
  std::uniform_real_distribution<Real> u(0.0, 1.0);
  for (std::size_t k = 0; k < count; ++k) {
    const Real t = (static_cast<Real>(k) + u(rng)) / static_cast<Real>(count);
    out.push_back(a + (b - a) * t);
  }
}

/// Splits n into counts proportional to `weights` (largest remainder), summing to n.
std::vector<std::size_t> apportion(const std::vector<Real>& weights, std::size_t n) {
  const Real total = std::accumulate(weights.begin(), weights.end(), 0.0);
  std::vector<std::size_t> counts(weights.size(), 0);
  if (total <= 0) return counts;
  std::vector<std::pair<Real, std::size_t>> remainders;
  std::size_t assigned = 0;
  for (std::size_t k = 0; k < weights.size(); ++k) {
    const Real exact = static_cast<Real>(n) * weights[k] / total;
    counts[k] = static_cast<std::size_t>(std::floor(exact));
    assigned += counts[k];
    remainders.emplace_back(exact - std::floor(exact), k);
  }
  std::sort(remainders.begin(), remainders.end(), [](auto& x, auto& y) { return x.first > y.first; });
  for (std::size_t k = 0; assigned < n && k < remainders.size(); ++k, ++assigned)
    ++counts[remainders[k].second];
  return counts;
}

/// Number of fine spheres among n that brings the expected fine mass ratio nearest to M.
std::size_t fine_count(const PsdParams& p, std::size_t n) {
  const Real mf = mean_cube_uniform(p.fine_diameter_min, p.fine_diameter_max);
  const Real mc = mean_cube_uniform(p.coarse_diameter_min, p.coarse_diameter_max);
  std::size_t best = 0;
  Real best_err = 2.0;
  for (std::size_t nf = 0; nf <= n; ++nf) {
    const Real fine = static_cast<Real>(nf) * mf, coarse = static_cast<Real>(n - nf) * mc;
    const Real err = std::abs(fine / (fine + coarse) - p.fine_mass_ratio);
    if (err < best_err) {
      best_err = err;
      best = nf;
    }
  }
  return best;
}

}  // namespace

std::string to_string(PsdKind kind) {
  switch (kind) {
    case PsdKind::monodisperse: return "monodisperse";
    case PsdKind::bidisperse: return "bidisperse";
    case PsdKind::sieve: return "sieve";
  }
  return "unknown";
}

std::vector<Real> sample_diameters(const PsdParams& psd, std::size_t n, std::mt19937_64& rng) {
  std::vector<Real> d;
  d.reserve(n);
  switch (psd.kind) {
    case PsdKind::monodisperse: d.assign(n, psd.diameter); break;
    case PsdKind::bidisperse: {
      const std::size_t nf = fine_count(psd, n);
      append_stratified(d, nf, psd.fine_diameter_min, psd.fine_diameter_max, rng);
      append_stratified(d, n - nf, psd.coarse_diameter_min, psd.coarse_diameter_max, rng);
      break;
    }
    case PsdKind::sieve: {
      const auto& D = psd.sieve_diameters;
      const auto& P = psd.sieve_passing;
      // Interval 0 is the mass passing the smallest sieve, put at that diameter.
      std::vector<Real> weights{P[0] / std::pow(D[0], 3)};
      for (std::size_t k = 1; k < D.size(); ++k)
        weights.push_back((P[k] - P[k - 1]) / mean_cube_uniform(D[k - 1], D[k]));
      const auto counts = apportion(weights, n);
      append_stratified(d, counts[0], D[0], D[0], rng);
      for (std::size_t k = 1; k < D.size(); ++k) append_stratified(d, counts[k], D[k - 1], D[k], rng);
      break;
    }
  }
  std::shuffle(d.begin(), d.end(), rng);
  return d;
}

Real mass_fraction_finer(const std::vector<Real>& diameters, Real d) {
  Real below = 0.0, total = 0.0;
  for (Real x : diameters) {
    const Real m = x * x * x;
    total += m;
    if (x < d) below += m;
  }
  return total > 0 ? below / total : 0.0;
}

}  // namespace p2f::particles
