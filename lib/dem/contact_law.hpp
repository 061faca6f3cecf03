#pragma once
/// \file Contact laws, chosen at run time from a small table (docs/code_map.md "Where a new thing goes").
///
/// A law is a struct of static functions giving the normal force and the stiffnesses of a contact
/// from its overlap; the force loops (detail/contact_kernels.hpp) are instantiated once per law.
/// Adding a law (e.g. Hertz-Mindlin) is one header with its struct plus one row in
/// contact_law.cpp's table.

#include "core/types.hpp"

#include <string>
#include <vector>

namespace p2f::dem {

/// The contact laws pore2field knows.
enum class ContactLawKind { linear };

/// YAML name of a law ("linear").
std::string to_string(ContactLawKind kind);
/// Every law's name, in table order (for error messages and docs).
std::vector<std::string> contact_law_names();
/// The law called `name`, or false when there is none.
bool parse_contact_law(const std::string& name, ContactLawKind& kind);
/// Every law's name, indexed by the enum's value (for the state files).
const std::vector<std::string>& enum_names(ContactLawKind);

/// Linear elastic normal spring and incremental tangential spring (docs/model.md section 1,
/// eq. 1-3): K_n = 2 E R_i R_j / (R_i + R_j), F_n = K_n d, K_t = alpha K_n.
struct LinearSpringLaw {
  /// Normal stiffness of a sphere-sphere contact [N/m] (eq. 3).
  static Real normal_stiffness(Real ri, Real rj, Real young, Real /*overlap*/) {
    return 2.0 * young * ri * rj / (ri + rj);
  }
  /// Normal stiffness of a sphere-wall contact [N/m]: the limit R_j -> infinity, 2 E R_i.
  static Real wall_normal_stiffness(Real ri, Real young, Real /*overlap*/) { return 2.0 * young * ri; }
  /// Normal force [N] for a stiffness and an overlap d > 0 (eq. 1).
  static Real normal_force(Real kn, Real overlap) { return kn * overlap; }
  /// Elastic energy stored in the normal spring [J].
  static Real normal_energy(Real kn, Real overlap) { return 0.5 * kn * overlap * overlap; }
};

}  // namespace p2f::dem
