#pragma once
/// \file The grain material of a sample (docs/model.md section 1, eq. 1-3).

#include "core/state_fields.hpp"
#include "core/types.hpp"

namespace p2f::particles {

/// Material of the spheres (YAML section `material`). One material per sample, as in the paper.
struct Material {
  /// Grain density rho [kg/m^3] (glass beads: 2500).
  Real density = 2500.0;
  /// Contact Young's modulus E [Pa]: K_n = 2 E R_i R_j / (R_i + R_j) (eq. 3). The default gives
  /// sigma / E = 1e-3 at the packer's 10 kPa (overlaps ~0.1 % of the radius, docs/model.md
  /// section 2); the time step grows as 1 / sqrt(E).
  Real young_modulus = 1e7;
  /// alpha = K_t / K_n [-], in [0, 1].
  Real stiffness_ratio = 0.5;
  /// Contact friction angle phi [rad], in [0, pi/2): |F_t| <= tan(phi) F_n.
  Real friction_angle = 0.5235987755982988;  // 30 deg

  /// Throws InputError (without location) naming the first rule broken.
  void validate() const;
};

template <class Self, class V>
  requires state::Of<Self, Material>
void describe(Self& m, V& v) {
  v.field("density", m.density, "kg/m^3");
  v.field("young_modulus", m.young_modulus, "Pa");
  v.field("stiffness_ratio", m.stiffness_ratio, "1");
  v.field("friction_angle", m.friction_angle, "rad");
}

}  // namespace p2f::particles
