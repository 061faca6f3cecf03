#pragma once
/// \file Measures of the DEM state (docs/model.md section 1): unbalanced force, coordination,
/// energies, porosity, the Love-Weber stress tensor and the wall stresses.

#include "core/box_faces.hpp"
#include "core/types.hpp"
#include "dem/engine.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>

namespace p2f::dem {

/// A snapshot of the sample's state. Stresses are compressive positive [Pa].
struct DemMeasures {
  std::int64_t step = 0;
  Real time = 0.0;             ///< [s]
  Real time_step = 0.0;        ///< [s]
  /// Mean |resultant force| over the spheres divided by the mean |contact force| over the
  /// contacts (sphere-sphere and sphere-wall) [-]; 0 at static equilibrium.
  Real unbalanced_force = 0.0;
  std::size_t n_contacts = 0;       ///< Touching sphere-sphere pairs.
  std::size_t n_wall_contacts = 0;  ///< Touching sphere-wall pairs.
  /// 2 n_contacts / N [-].
  Real coordination = 0.0;
  /// Coordination of the spheres with at least 2 contacts (walls included) [-]: rattlers out.
  Real mechanical_coordination = 0.0;
  Real kinetic_energy = 0.0;   ///< [J]
  Real elastic_energy = 0.0;   ///< [J]
  /// 1 - (solid volume inside the walls) / (box volume) [-].
  Real porosity = 0.0;
  /// Largest overlap divided by the smaller radius of its pair [-].
  Real max_overlap_ratio = 0.0;
  /// Love-Weber stress (1/V) sum_c f_c (x) l_c over sphere-sphere and sphere-wall contacts [Pa].
  Eigen::Matrix3d stress = Eigen::Matrix3d::Zero();
  /// trace(stress) / 3 [Pa].
  Real mean_stress = 0.0;
  /// Normal stress on each wall [Pa].
  std::array<Real, n_walls> wall_stress{};
  Box box;  ///< Current wall positions [m].
};

/// Measures the engine's current state (O(N + contacts), serial sums: deterministic).
DemMeasures measure(const DemEngine& engine);

}  // namespace p2f::dem
