#pragma once
/// \file Dense random sphere packings for the permeability benchmark, made by geometric
/// overlap relaxation (no dynamics): a loose random cloud is grown step by step and after each
/// growth step the overlaps are removed by moving the spheres apart (collective
/// rearrangement, as in Jodrey & Tory 1985). Honest and quick, but not mechanically stable:
/// the real packer (growth and lubrication by DEM, docs/model.md section 2) replaces it.

#include "particles/packing.hpp"
#include "particles/psd.hpp"

#include <cstdint>

namespace p2f::bench {

/// Options of the generator.
struct DensePackingParams {
  std::int64_t n = 5000;            ///< Number of spheres.
  double target_porosity = 0.40;    ///< Porosity to reach [-].
  double max_overlap = 1e-3;        ///< Largest remaining overlap / smaller radius [-].
  std::uint64_t seed = 1;
};

/// Result with the porosity actually reached (lower bound of what relaxation could resolve).
struct DensePacking {
  particles::Packing packing;
  double porosity = 0;
  int growth_steps = 0;
  double worst_overlap = 0;  ///< Largest overlap / smaller radius [-].
};

/// Builds the packing. Stops growing when the overlaps cannot be relaxed any more (jamming),
/// and reports the porosity reached.
DensePacking make_dense_packing(const particles::PsdParams& psd, const DensePackingParams& params);

}  // namespace p2f::bench
