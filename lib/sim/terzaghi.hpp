#pragma once
/// \file Terzaghi's one-dimensional consolidation (the analytic reference of the oedometer
/// case): a layer of height H drained at the top, impermeable at the bottom, loaded at t = 0 by
/// a total stress step ds. With c_v = K M / mu (K intrinsic permeability [m^2], M oedometric
/// modulus [Pa], mu viscosity [Pa s]) and T = c_v t / H^2:
///   u(z, t) = sum_m (2 ds / a_m) sin(a_m (H - z) / H) exp(-a_m^2 T),  a_m = pi (2m + 1) / 2,
///   U(T) = settlement / final settlement = 1 - sum_m (2 / a_m^2) exp(-a_m^2 T),
/// z measured up from the impermeable bottom.

#include "core/types.hpp"

namespace p2f::sim {

struct Terzaghi {
  Real height = 1.0;             ///< H [m]
  Real load = 1.0;               ///< ds [Pa]
  Real consolidation_coefficient = 1.0;  ///< c_v = K M / mu [m^2/s]

  /// Time factor T = c_v t / H^2 [-].
  Real time_factor(Real t) const { return consolidation_coefficient * t / (height * height); }
  /// Excess pore pressure at height z above the bottom and time t > 0 [Pa].
  Real pressure(Real z, Real t) const;
  /// Degree of consolidation U at time t (0 at t = 0, -> 1) [-].
  Real degree(Real t) const;
};

}  // namespace p2f::sim
