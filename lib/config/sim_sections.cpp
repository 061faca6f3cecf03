// YAML sections of the fluid and the coupled scenarios: `flow`, `permeameter`, `coupling`,
// `linear_solver` and `stages` (an ordered mapping: stage name -> settings; docs/config.md).

#include "config/detail/sections.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace p2f::config::detail {

void read_section(MapReader& r, pfv::FlowParams& p) {
  r.quantity("viscosity", p.viscosity, units::viscosity, Positive{});
  r.number("conductance_factor", p.conductance_factor, Positive{});
  r.boolean("wall_radius_correction", p.wall_radius_correction);
  r.finish();
  r.check([&] { p.validate(); });
}

void read_section(MapReader& r, pfv::PermeameterParams& p) {
  std::vector<double> axes(p.axes.begin(), p.axes.end());
  r.number_list("axes", axes, InRange{0, 2});
  p.axes.assign(axes.begin(), axes.end());
  r.boolean("tensor", p.tensor);
  r.quantity("pressure_drop", p.pressure_drop, units::pressure, Positive{});
  r.quantity("fluid_density", p.fluid_density, units::density, Positive{});
  r.quantity("gravity", p.gravity, units::acceleration, Positive{});
  r.finish();
  r.check([&] { p.validate(); });
}

void read_section(MapReader& r, sim::CouplingParams& p) {
  r.quantity("bulk_modulus", p.bulk_modulus, units::pressure, NonNegative{});
  r.integer("remesh_interval", p.remesh_interval, AtLeast{0});
  r.number("remesh_displacement", p.remesh_displacement, Positive{});
  r.boolean("viscous_forces", p.viscous_forces);
  r.boolean("buoyancy", p.buoyancy);
  r.quantity("fluid_density", p.fluid_density, units::density, Positive{});
  r.integer("solve_interval", p.solve_interval, AtLeast{0});
  r.integer("background_remesh", p.background_remesh, AtLeast{0});
  r.integer("drag_iterations", p.drag_iterations, AtLeast{1});
  r.integer("threads", p.threads, InRange{1, 2});
  r.finish();
  r.check([&] { p.validate(); });
}

void read_section(MapReader& r, linalg::SolverParams& p) {
  r.enumeration("kind", p.kind,
                {{"automatic", linalg::SolverKind::automatic}, {"cholmod", linalg::SolverKind::cholmod},
                 {"amg_cg", linalg::SolverKind::amg_cg}});
  r.number("relative_tolerance", p.relative_tolerance, InOpenRange{0.0, 1.0});
  r.integer("max_iterations", p.max_iterations, AtLeast{1});
  r.integer("max_refinement_steps", p.max_refinement_steps, AtLeast{0});
  r.integer("threads", p.threads, AtLeast{0});
  r.integer("direct_max_unknowns", p.direct_max_unknowns, AtLeast{0});
  r.finish();
  r.check([&] { p.validate(); });
}

namespace {

void read_wall(MapReader& r, dem::WallControl& c) {
  r.enumeration("mode", c.mode,
                {{"fixed", dem::WallMode::fixed}, {"velocity", dem::WallMode::velocity}, {"stress", dem::WallMode::stress}});
  r.quantity("velocity", c.velocity, units::velocity);
  r.quantity("target_stress", c.target_stress, units::pressure, NonNegative{});
  r.number("servo_gain", c.servo_gain, Range{0.0, 1.0, false, true});
  r.quantity("max_velocity", c.max_velocity, units::velocity, NonNegative{});
  r.finish();
}

void read_stage(MapReader& r, sim::StageParams& p) {
  r.enumeration("kind", p.kind,
                {{"settle", sim::StageKind::settle}, {"pack", sim::StageKind::pack}, {"load", sim::StageKind::load},
                 {"permeameter", sim::StageKind::permeameter}, {"consolidation", sim::StageKind::consolidation},
                 {"flow", sim::StageKind::flow}, {"shear", sim::StageKind::shear}, {"seepage", sim::StageKind::seepage}});
  const bool dem_stage = p.kind == sim::StageKind::settle || p.kind == sim::StageKind::consolidation ||
                         p.kind == sim::StageKind::flow || p.kind == sim::StageKind::shear ||
                         p.kind == sim::StageKind::seepage;
  const bool coupled = p.kind == sim::StageKind::consolidation || p.kind == sim::StageKind::flow;
  if (p.kind == sim::StageKind::load) r.string("packing", p.packing);
  if (dem_stage) {
    MapReader walls = r.section("walls");
    for (int w = 0; w < n_walls; ++w) {
      MapReader face = walls.section(wall_name(w));
      read_wall(face, p.walls.faces[static_cast<std::size_t>(w)]);
    }
    walls.finish();
    r.number("max_unbalanced_force", p.max_unbalanced_force, InOpenRange{0.0, 1.0});
    r.integer("max_steps", p.max_steps, AtLeast{1});
  }
  if (coupled) {
    MapReader pressure = r.section("pressure");
    for (int w = 0; w < n_walls; ++w) {
      if (!pressure.has(wall_name(w))) continue;
      auto& f = p.pressure[static_cast<std::size_t>(w)];
      f.imposed_pressure = true;
      pressure.quantity(wall_name(w), f.pressure, units::pressure);
    }
    pressure.finish();
    r.quantity("duration", p.duration, units::time, Positive{});
    r.integer("record_interval", p.record_interval, AtLeast{1});
    r.integer("output_interval", p.output_interval, AtLeast{0});
  }
  if (p.kind == sim::StageKind::flow && r.has("flux")) {
    MapReader flux = r.section("flux");
    for (int w = 0; w < n_walls; ++w) {
      if (!flux.has(wall_name(w))) continue;
      flux.quantity(wall_name(w), p.flux[static_cast<std::size_t>(w)], units::flow_rate);
      if (p.pressure[static_cast<std::size_t>(w)].imposed_pressure)
        throw input_error(flux.location(), flux.path() + "." + std::string(wall_name(w)),
                          fmt::format("{}", p.flux[static_cast<std::size_t>(w)]),
                          "the face also has a pressure (stages.<name>.pressure): impose one or the other");
    }
    flux.finish();
  }
  if (p.kind == sim::StageKind::flow && r.has("injection")) {
    MapReader inj = r.section("injection");
    inj.vec3("position", p.injection_position, InRange{0.0, 1.0});
    inj.quantity("rate", p.injection_rate, units::flow_rate);
    inj.finish();
    if (p.injection_rate == 0.0)
      throw input_error(inj.location(), inj.path() + ".rate", "0", "an injection needs a nonzero rate");
  }
  if (p.kind == sim::StageKind::seepage) {
    r.vec3("mean_gradient", p.mean_gradient, units::pressure_gradient);
    r.quantity("duration", p.duration, units::time, Positive{});
    r.integer("solve_interval", p.solve_interval, AtLeast{1});
    r.integer("record_interval", p.record_interval, AtLeast{1});
    r.integer("output_interval", p.output_interval, AtLeast{0});
    if (!(p.duration > 0))
      throw input_error(r.location(), r.path() + ".duration", "0", "a seepage stage needs a duration > 0");
  }
  if (p.kind == sim::StageKind::shear || (p.kind == sim::StageKind::seepage && r.has("shear"))) {
    MapReader sh = r.section("shear");
    sh.enumeration("flow", p.shear_flow, {{"x", 0}, {"y", 1}, {"z", 2}});
    sh.enumeration("gradient", p.shear_gradient, {{"x", 0}, {"y", 1}, {"z", 2}});
    sh.quantity("rate", p.shear_rate, units::frequency);
    sh.finish();
    if (p.shear_flow == p.shear_gradient)
      throw input_error(sh.location(), sh.path() + ".gradient", "xyz"[p.shear_gradient] + std::string(),
                        "must differ from the flow axis");
    if (!(p.shear_rate != 0.0))
      throw input_error(sh.location(), sh.path() + ".rate", "0", "a shear stage needs a nonzero rate (1/s)");
  }
  if (p.kind == sim::StageKind::shear) {
    r.number("strain", p.strain, Positive{});
    r.integer("record_interval", p.record_interval, AtLeast{1});
    r.integer("output_interval", p.output_interval, AtLeast{0});
    if (!(p.strain > 0))
      throw input_error(r.location(), r.path() + ".strain", "0", "a shear stage needs the shear strain to reach (> 0)");
  }
  if (p.kind == sim::StageKind::consolidation) {
    r.quantity("load", p.load, units::pressure, Positive{});
    r.boolean("reference", p.reference);
    r.integer("layers", p.layers, AtLeast{1});
  }
  r.finish();
  if (coupled && !(p.duration > 0))
    throw input_error(r.location(), r.path() + ".duration", "0", "a coupled stage needs a duration > 0");
  if (p.kind == sim::StageKind::load && p.packing.empty())
    throw input_error(r.location(), r.path() + ".packing", "\"\"", "a load stage needs a packing file");
}

}  // namespace

void read_stages(MapReader& r, std::vector<sim::StageParams>& stages) {
  for (const std::string& name : r.keys()) {
    sim::StageParams p;
    p.name = name;
    MapReader s = r.section(name);
    // A stage's name is part of output file names (<name>_<stage>.csv) and of key paths
    // (stages.<stage>.kind): one plain word (a fuzzer found "a atages:... r\"" accepted).
    const bool plain = std::all_of(name.begin(), name.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    });
    if (!plain)
      throw input_error(s.location(), "stages", fmt::format("\"{}\"", name),
                        "a stage name is one word of letters, digits, '_' and '-' (it names output files)");
    read_stage(s, p);
    stages.push_back(std::move(p));
  }
  r.finish();
}

}  // namespace p2f::config::detail
