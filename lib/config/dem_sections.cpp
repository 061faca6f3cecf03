// YAML sections of lib/particles' material, lib/dem and lib/packing: `material`, `dem`, `pack`
// (keys = field names, docs/config.md). Angles are quantities: "30 deg" (a plain number is
// radians, as every plain number is SI).

#include "config/detail/sections.hpp"

#include <numbers>

namespace p2f::config::detail {

void read_section(MapReader& r, particles::Material& p) {
  r.quantity("density", p.density, units::density, Positive{});
  r.quantity("young_modulus", p.young_modulus, units::pressure, Positive{});
  r.number("stiffness_ratio", p.stiffness_ratio, InRange{0.0, 1.0});
  r.quantity("friction_angle", p.friction_angle, units::dimensionless,
             Range{0.0, std::numbers::pi / 2, true, false});
  r.finish();
  r.check([&] { p.validate(); });
}

void read_section(MapReader& r, dem::DemParams& p) {
  r.quantity("time_step", p.time_step, units::time, NonNegative{});
  r.number("time_step_safety", p.time_step_safety, Range{0.0, 1.0, false, true});
  r.number("damping", p.damping, Range{0.0, 1.0, true, false});
  r.vec3("gravity", p.gravity, units::acceleration);
  r.number("verlet_margin", p.verlet_margin, Range{0.0, 10.0, false, true});
  r.enumeration("contact_law", p.contact_law, {{"linear", dem::ContactLawKind::linear}});
  r.integer("threads", p.threads, AtLeast{0});
  r.integer("check_interval", p.check_interval, AtLeast{1});
  r.number("max_overlap_ratio", p.max_overlap_ratio, Range{0.0, 1.0, false, true});
  r.finish();
  r.check([&] { p.validate(); });
}

void read_section(MapReader& r, packing::PackParams& p) {
  r.number("target_porosity", p.target_porosity, InOpenRange{0.0, 1.0});
  r.number("porosity_tolerance", p.porosity_tolerance, InOpenRange{0.0, 0.1});
  r.quantity("target_stress", p.target_stress, units::pressure, Positive{});
  r.number("friction_factor", p.friction_factor, InOpenRange{0.0, 1.0});
  r.integer("lubrication_interval", p.lubrication_interval, AtLeast{1});
  r.integer("growth_interval", p.growth_interval, AtLeast{1});
  r.number("max_unbalanced_force", p.max_unbalanced_force, InOpenRange{0.0, 1.0});
  r.integer("history_interval", p.history_interval, AtLeast{1});
  r.integer("max_steps", p.max_steps, AtLeast{1});
  r.finish();
  r.check([&] { p.validate(); });
}

}  // namespace p2f::config::detail
