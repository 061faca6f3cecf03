#include "sim/terzaghi.hpp"

#include <cmath>
#include <numbers>

namespace p2f::sim {

namespace {
// Terms until exp(-a_m^2 T) < 1e-16 or the series' slow early-time convergence is served.
int n_terms(Real T) {
  if (T <= 0) return 2000;
  const int m = static_cast<int>(std::ceil(std::sqrt(37.0 / T) / std::numbers::pi)) + 2;
  return std::min(m, 2000);
}
}  // namespace

Real Terzaghi::pressure(Real z, Real t) const {
  const Real T = time_factor(t);
  Real u = 0;
  for (int m = 0, n = n_terms(T); m < n; ++m) {
    const Real a = std::numbers::pi * (2 * m + 1) / 2;
    u += 2 * load / a * std::sin(a * (height - z) / height) * std::exp(-a * a * T);
  }
  return u;
}

Real Terzaghi::degree(Real t) const {
  const Real T = time_factor(t);
  if (T <= 0) return 0.0;
  Real s = 0;
  for (int m = 0, n = n_terms(T); m < n; ++m) {
    const Real a = std::numbers::pi * (2 * m + 1) / 2;
    s += 2 / (a * a) * std::exp(-a * a * T);
  }
  return 1.0 - s;
}

}  // namespace p2f::sim
