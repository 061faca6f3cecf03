#pragma once
/// \file Parameters of the packer (YAML section `pack`): plain data (packer.hpp runs them).

#include "core/types.hpp"

#include <cstdint>

namespace p2f::packing {

/// Parameters of the packer (YAML section `pack`).
struct PackParams {
  /// Porosity to reach [-], in (0, 1).
  Real target_porosity = 0.38;
  /// Accepted distance to the target [-], > 0: friction stops decreasing once the porosity is
  /// in [target, target + tolerance / 2] (the relaxation that follows compacts a little further).
  Real porosity_tolerance = 0.002;
  /// Mean stress held during growth and lubrication [Pa], > 0 (sigma / E ~ 1e-4 .. 1e-3 keeps
  /// overlaps small).
  Real target_stress = 1e4;
  /// Factor on tan(phi) at each lubrication step [-], in (0, 1).
  Real friction_factor = 0.95;
  /// Steps between two friction decreases [-], >= 1.
  std::int64_t lubrication_interval = 300;
  /// Steps between two growth updates [-], >= 1.
  std::int64_t growth_interval = 5;
  /// Unbalanced force below which the packing counts as stable [-], > 0.
  Real max_unbalanced_force = 0.01;
  /// Steps between two history rows [-], >= 1.
  std::int64_t history_interval = 100;
  /// Give up (RunError with what was reached) after this many steps [-], >= 1.
  std::int64_t max_steps = 5'000'000;

  /// Throws InputError (without location) naming the first rule broken.
  void validate() const;
};

}  // namespace p2f::packing
