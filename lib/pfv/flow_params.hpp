#pragma once
/// \file Parameters of the pore-scale flow model (YAML section `flow`) and the conditions on
/// the box faces: plain data (pore_flow.hpp solves with them).

#include "core/box_faces.hpp"
#include "core/types.hpp"

#include <array>

namespace p2f::pfv {

/// Fluid and conductance-model parameters.
struct FlowParams {
  /// Dynamic viscosity of the fluid [Pa s], > 0.
  Real viscosity = 1e-3;
  /// Multiplier of every throat conductance [-], > 0 (the reference implementation's
  /// "permeability factor"; 1 is the model of docs/model.md section 3).
  Real conductance_factor = 1.0;
  /// Multiply the hydraulic radius of throats with one or two wall vertices by 2^-1/4 or
  /// 4^-1/4, as the reference implementation does for its slip walls.
  bool wall_radius_correction = true;

  void validate() const;
};

/// Condition on one box face.
struct FaceCondition {
  bool imposed_pressure = false;  ///< false: no flux through the face.
  Real pressure = 0.0;            ///< Imposed pressure [Pa] when imposed_pressure.
};

/// Conditions on the six faces, indexed by Wall (core/box_faces.hpp).
using BoundaryConditions = std::array<FaceCondition, n_walls>;

}  // namespace p2f::pfv
