#pragma once
/// \file Permeameter parameters (YAML section `permeameter`, options of `pore2field perm`):
/// plain data (permeability.hpp measures with them).

#include "core/types.hpp"

#include <vector>

namespace p2f::pfv {

/// Permeameter parameters (YAML section `permeameter`, options of `pore2field perm`).
struct PermeameterParams {
  /// Flow axes to measure: any of 0 (x), 1 (y), 2 (z).
  std::vector<int> axes{2};
  /// Report the permeability tensor: walled, its diagonal (all three axes); a periodic cell
  /// always gives the full tensor (one factorisation, three solves).
  bool tensor = false;
  /// Pressure drop p_in - p_out between the min and max faces of the axis [Pa], > 0.
  Real pressure_drop = 1.0;
  /// Fluid density for the hydraulic conductivity k = K rho g / mu [kg/m^3], > 0.
  Real fluid_density = 1000.0;
  /// Gravity for the hydraulic conductivity [m/s^2], > 0.
  Real gravity = 9.81;

  void validate() const;
};

}  // namespace p2f::pfv
