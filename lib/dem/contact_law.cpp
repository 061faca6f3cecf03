// The contact-law table: one row per law, each instantiating the force passes for its struct.

#include "dem/contact_law.hpp"

#include "dem/detail/contact_kernels.hpp"

#include <array>

namespace p2f::dem {
namespace detail {
namespace {

template <class Law>
constexpr ContactLawKernels row(const char* name, ContactLawKind) {
  return {name, &sphere_sphere_forces<Law>, &sphere_wall_forces<Law>, &slot_energy<Law, PairContacts>,
          &slot_energy<Law, WallContacts>, &geometric_normal_energy<Law>,
          &geometric_wall_energy<Law>};
}

// Index = ContactLawKind value.
const std::array<ContactLawKernels, 1> table = {
    row<LinearSpringLaw>("linear", ContactLawKind::linear),
};

}  // namespace

const ContactLawKernels& kernels_of(ContactLawKind kind) { return table.at(static_cast<std::size_t>(kind)); }

}  // namespace detail

std::string to_string(ContactLawKind kind) { return detail::kernels_of(kind).name; }

std::vector<std::string> contact_law_names() {
  std::vector<std::string> names;
  for (const auto& r : detail::table) names.emplace_back(r.name);
  return names;
}

const std::vector<std::string>& enum_names(ContactLawKind) {
  static const std::vector<std::string> names = contact_law_names();  // the table is in enum order
  return names;
}

bool parse_contact_law(const std::string& name, ContactLawKind& kind) {
  for (std::size_t k = 0; k < detail::table.size(); ++k) {
    if (name == detail::table[k].name) {
      kind = static_cast<ContactLawKind>(k);
      return true;
    }
  }
  return false;
}

}  // namespace p2f::dem
