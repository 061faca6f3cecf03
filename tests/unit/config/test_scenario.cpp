#include "config/scenario.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

using namespace p2f;
using namespace p2f::config;
using p2f::particles::PsdKind;

namespace {

std::string error_of(const std::string& yaml) {
  try {
    parse_scenario(yaml, "case.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  FAIL("expected an InputError for: " << yaml);
  return {};
}

/// Every field of two scenarios is equal (the source name aside).
void check_same(const Scenario& a, const Scenario& b) {
  CHECK(a.psd.kind == b.psd.kind);
  CHECK(a.psd.diameter == b.psd.diameter);
  CHECK(a.psd.fine_mass_ratio == b.psd.fine_mass_ratio);
  CHECK(a.psd.fine_diameter_min == b.psd.fine_diameter_min);
  CHECK(a.psd.fine_diameter_max == b.psd.fine_diameter_max);
  CHECK(a.psd.coarse_diameter_min == b.psd.coarse_diameter_min);
  CHECK(a.psd.coarse_diameter_max == b.psd.coarse_diameter_max);
  CHECK(a.psd.sieve_diameters == b.psd.sieve_diameters);
  CHECK(a.psd.sieve_passing == b.psd.sieve_passing);
  CHECK(a.cloud.n == b.cloud.n);
  CHECK(a.cloud.porosity == b.cloud.porosity);
  CHECK(a.cloud.aspect == b.cloud.aspect);
  CHECK(a.cloud.seed == b.cloud.seed);
  CHECK(a.output.directory == b.output.directory);
  CHECK(a.output.name == b.output.name);
  CHECK(a.output.write_text == b.output.write_text);
  CHECK(a.resolved_yaml == b.resolved_yaml);
}

std::string read_source_file(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const char* const sieve_case =
    "psd:\n"
    "  kind: sieve\n"
    "  sieve_diameters: [0.5 mm, 1 mm, 2 mm, 4 mm]\n"
    "  sieve_passing: [0, 0.2, 0.7, 1]\n"
    "cloud:\n"
    "  n: 123\n"
    "  porosity: 0.6666666666666666\n"
    "  aspect: [1, 2.5, 0.1]\n"
    "  seed: 18446744073709551615\n"
    "output:\n"
    "  directory: \"out dir/with: colon\"\n"
    "  name: caf\xC3\xA9\n"
    "  write_text: false\n";

}  // namespace

TEST_CASE("config: an empty scenario takes every default", "[config]") {
  for (const char* text : {"", "# only a comment\n", "~\n", "{}\n"}) {
    INFO(text);
    const Scenario s = parse_scenario(text, "case.yaml");
    Scenario defaults;
    defaults.source = "case.yaml";
    defaults.resolved_yaml = s.resolved_yaml;
    check_same(s, defaults);
    CHECK(s.source == "case.yaml");
  }
}

TEST_CASE("config: an absent section keeps its defaults while others are read", "[config]") {
  const Scenario s = parse_scenario("cloud:\n  n: 10\n", "case.yaml");
  CHECK(s.cloud.n == 10);
  CHECK(s.cloud.porosity == 0.7);
  CHECK(s.psd.kind == PsdKind::monodisperse);
  CHECK(s.output.name == "result");
}

TEST_CASE("config: quantities are converted to SI", "[config]") {
  const Scenario s =
      parse_scenario("psd:\n  diameter: 0.5 mm\n  coarse_diameter_max: 0.4 cm\n", "case.yaml");
  CHECK(s.psd.diameter == 5e-4);
  CHECK(s.psd.coarse_diameter_max == 4e-3);
  CHECK(parse_scenario("psd:\n  diameter: 5e-4\n", "case.yaml").psd.diameter == 5e-4);
  CHECK(parse_scenario("psd:\n  diameter: 500 um\n", "case.yaml").psd.diameter == 5e-4);
}

TEST_CASE("config: the example config/permeameter.yaml parses", "[config]") {
  const std::string path = P2F_SOURCE_DIR "/config/permeameter.yaml";
  const Scenario s = load_scenario(path);
  CHECK(s.source == path);
  CHECK(s.psd.kind == PsdKind::bidisperse);
  CHECK(s.psd.fine_mass_ratio == 0.3);
  CHECK(s.psd.fine_diameter_min == 0.50e-3);
  CHECK(s.psd.fine_diameter_max == 0.63e-3);
  CHECK(s.psd.coarse_diameter_min == 2.80e-3);
  CHECK(s.psd.coarse_diameter_max == 3.15e-3);
  CHECK(s.cloud.n == 3000);
  CHECK(s.cloud.porosity == 0.7);
  CHECK(s.cloud.seed == 1);
  CHECK(s.output.directory == "p2f_out");
  CHECK(s.output.name == "permeameter");
  REQUIRE(s.stages.size() == 2);
  CHECK(s.stages[0].name == "pack");
  CHECK(s.stages[0].kind == p2f::sim::StageKind::pack);
  CHECK(s.stages[1].kind == p2f::sim::StageKind::permeameter);
  CHECK(s.permeameter.axes == std::vector<int>{0, 1, 2});
}

TEST_CASE("config: the resolved YAML parses back to an identical scenario", "[config]") {
  for (const char* text : {"", sieve_case, "psd:\n  kind: bidisperse\n  fine_mass_ratio: 0.1\n"}) {
    INFO(text);
    const Scenario first = parse_scenario(text, "case.yaml");
    const Scenario second = parse_scenario(first.resolved_yaml, "resolved.yaml");
    check_same(first, second);
  }
  const Scenario example = load_scenario(P2F_SOURCE_DIR "/config/permeameter.yaml");
  check_same(example, parse_scenario(example.resolved_yaml, "resolved.yaml"));
}

TEST_CASE("config: the resolved YAML holds every setting in SI numbers", "[config]") {
  const Scenario s = parse_scenario("psd:\n  diameter: 0.5 mm\n", "case.yaml");
  CHECK_THAT(s.resolved_yaml, Catch::Contains("  diameter: 0.0005  # [m]\n"));
  CHECK_THAT(s.resolved_yaml,
             Catch::Contains("  kind: monodisperse  # monodisperse | bidisperse | sieve\n"));
  CHECK_THAT(s.resolved_yaml, Catch::Contains("  name: \"result\"\n"));
  CHECK_THAT(s.resolved_yaml, Catch::Contains("  aspect: [1, 1, 1]\n"));
  CHECK_THAT(s.resolved_yaml, Catch::StartsWith("# pore2field scenario"));
}

TEST_CASE("config: resolved_key_paths lists every setting in order", "[config]") {
  const Scenario s = parse_scenario("", "case.yaml");
  CHECK(resolved_key_paths(s) ==
        std::vector<std::string>{
            "psd.kind", "psd.diameter", "psd.fine_mass_ratio", "psd.fine_diameter_min",
            "psd.fine_diameter_max", "psd.coarse_diameter_min", "psd.coarse_diameter_max",
            "psd.sieve_diameters", "psd.sieve_passing", "cloud.n", "cloud.porosity", "cloud.aspect",
            "cloud.seed", "cloud.periodic", "material.density", "material.young_modulus", "material.stiffness_ratio", "material.friction_angle", "dem.time_step", "dem.time_step_safety", "dem.damping", "dem.gravity", "dem.verlet_margin", "dem.contact_law", "dem.threads", "dem.check_interval", "dem.max_overlap_ratio", "pack.target_porosity", "pack.porosity_tolerance", "pack.target_stress", "pack.friction_factor", "pack.lubrication_interval", "pack.growth_interval", "pack.max_unbalanced_force", "pack.history_interval", "pack.max_steps", "flow.viscosity", "flow.conductance_factor", "flow.wall_radius_correction", "permeameter.axes", "permeameter.tensor", "permeameter.pressure_drop", "permeameter.fluid_density", "permeameter.gravity", "coupling.bulk_modulus", "coupling.remesh_interval", "coupling.remesh_displacement", "coupling.viscous_forces", "coupling.buoyancy", "coupling.fluid_density", "coupling.solve_interval", "coupling.background_remesh", "coupling.drag_iterations", "coupling.threads", "linear_solver.kind", "linear_solver.relative_tolerance", "linear_solver.max_iterations", "linear_solver.max_refinement_steps", "linear_solver.threads", "linear_solver.direct_max_unknowns", "output.directory", "output.name", "output.write_text", "output.checkpoint_interval"});
}

TEST_CASE("config: docs/config.md documents every resolved key", "[config]") {
  const std::string docs = read_source_file(P2F_SOURCE_DIR "/docs/config.md");
  const std::vector<std::string> paths = resolved_key_paths(parse_scenario("", "case.yaml"));
  REQUIRE(paths.size() >= 16);
  for (const std::string& path : paths) {
    INFO(path);
    // A table row of its own: "| `psd.diameter` |".
    CHECK_THAT(docs, Catch::Contains("| `" + path + "` |"));
  }
}

TEST_CASE("config: an unknown top-level key is rejected with a suggestion", "[config]") {
  CHECK(error_of("psd:\n  kind: sieve\n  sieve_diameters: [1 mm, 2 mm]\n  sieve_passing: [0, 1]\n"
                 "clod:\n  n: 3\n") == "case.yaml:5:1: clod (unknown key; did you mean 'cloud'?)");
  CHECK(error_of("solver: {}\n") ==
        "case.yaml:1:1: solver (unknown key; expected one of psd, cloud, material, dem, pack, flow, "
        "permeameter, coupling, linear_solver, stages, output)");
}

TEST_CASE("config: a scenario that is not a mapping is rejected", "[config]") {
  CHECK(error_of("3\n") ==
        "case.yaml:1:1: '3' (a scenario must be a mapping of sections: psd, cloud, output)");
  CHECK(error_of("- psd\n") ==
        "case.yaml:1:1: '[psd]' (a scenario must be a mapping of sections: psd, cloud, output)");
  CHECK(error_of("psd: [1]\n") ==
        "case.yaml:1:6: psd = [1] (must be a mapping: one 'key: value' per line)");
}

TEST_CASE("config: errors in each section name the file, line, column, key, value and rule",
          "[config]") {
  CHECK(error_of("psd:\n  kind: monodisperse\n  diamter: 1 mm\n") ==
        "case.yaml:3:3: psd.diamter (unknown key; did you mean 'diameter'?)");
  CHECK(error_of("psd:\n  kind: monodisperse\n  diameter: 3 kg\n") ==
        "case.yaml:3:13: psd.diameter = 3 kg (expected a length [m], got a mass [kg])");
  CHECK(error_of("psd:\n  diameter: -1 mm\n") ==
        "case.yaml:2:13: psd.diameter = -1 mm (must be > 0)");
  CHECK(error_of("cloud:\n  n: 0\n") == "case.yaml:2:6: cloud.n = 0 (must be >= 1)");
  CHECK(error_of("cloud:\n  porosity: 0.4\n") ==
        "case.yaml:2:13: cloud.porosity = 0.4 (must be in (0.5, 1))");
  CHECK(error_of("output:\n  write_text: yes\n") ==
        "case.yaml:2:15: output.write_text = yes (must be true or false)");
  CHECK(error_of("psd:\n  kind: [monodisperse\n") ==
        "case.yaml:3:1: malformed YAML: end of sequence flow not found");
}

TEST_CASE("config: a missing file is an InputError naming it", "[config]") {
  CHECK_THROWS_AS(load_scenario("does_not_exist.yaml"), InputError);
  CHECK_THROWS_WITH(load_scenario("does_not_exist.yaml"),
                    "cannot read 'does_not_exist.yaml': No such file or directory");
}

TEST_CASE("config: an empty file uses every default and messages name the file", "[config]") {
  const auto dir =
      std::filesystem::temp_directory_path() / ("p2f_test_scenario_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string empty = (dir / "empty.yaml").string();
  const std::string bad = (dir / "bad.yaml").string();
  std::ofstream(empty).flush();
  std::ofstream(bad) << "cloud:\n  n: -5\n";
  const Scenario s = load_scenario(empty);
  CHECK(s.cloud.n == 2000);
  CHECK(s.source == empty);
  CHECK_THROWS_WITH(load_scenario(bad), bad + ":2:6: cloud.n = -5 (must be >= 1)");
  std::filesystem::remove_all(dir);
}

TEST_CASE("config: material, dem and pack sections read angles, units and limits", "[config]") {
  const Scenario s = parse_scenario("material:\n  friction_angle: 20 deg\n  young_modulus: 50 MPa\n"
                                    "dem:\n  gravity: [0, 0, -9.81]\n  damping: 0.4\n"
                                    "pack:\n  target_porosity: 0.35\n  target_stress: 20 kPa\n",
                                    "case.yaml");
  CHECK(s.material.friction_angle == Catch::Detail::Approx(20.0 * 3.141592653589793 / 180.0).epsilon(1e-15));
  CHECK(s.material.young_modulus == 5e7);
  CHECK(s.dem.gravity[2] == -9.81);
  CHECK(s.dem.damping == 0.4);
  CHECK(s.pack.target_porosity == 0.35);
  CHECK(s.pack.target_stress == 2e4);
  CHECK_THROWS_WITH(parse_scenario("material:\n  friction_angle: 95 deg\n", "case.yaml"),
                    Catch::Contains("case.yaml:2:19: material.friction_angle"));
  CHECK_THROWS_WITH(parse_scenario("dem:\n  time_step: 1 kg\n", "case.yaml"),
                    Catch::Contains("case.yaml:2:14: dem.time_step = 1 kg (expected a time [s]"));
  CHECK_THROWS_WITH(parse_scenario("pack:\n  friction_factor: 1.2\n", "case.yaml"),
                    Catch::Contains("case.yaml:2:20: pack.friction_factor = 1.2"));
}

TEST_CASE("config: a stage name is one plain word (it names output files and key paths)", "[config][stages]") {
  CHECK(error_of("stages:\n  my/stage:\n    kind: settle\n") ==
        "case.yaml:2:3: stages = \"my/stage\" (a stage name is one word of letters, digits, '_' and '-' "
        "(it names output files))");
  // Found by fuzz_yaml: a name with dots and quotes was accepted and its resolved YAML unreadable.
  CHECK_THAT(error_of("stages:\n atages:\n a atages:... r\"\n"), Catch::Contains("a stage name is one word"));
  CHECK(parse_scenario("stages:\n  Stage_2-b: {kind: settle}\n", "case.yaml").stages[0].name == "Stage_2-b");
}

TEST_CASE("config: stages are read in file order with their walls and face pressures", "[config][stages]") {
  const Scenario s = parse_scenario(
      "stages:\n  pack: {kind: pack}\n  oedo:\n    kind: consolidation\n    walls:\n"
      "      z_max: {mode: stress, target_stress: 10 kPa}\n    pressure:\n      z_max: 0 Pa\n"
      "    load: 5 kPa\n    duration: 20 ms\n  perm: {kind: permeameter}\n",
      "case.yaml");
  REQUIRE(s.stages.size() == 3);
  CHECK(s.stages[0].name == "pack");
  CHECK(s.stages[1].name == "oedo");
  CHECK(s.stages[1].kind == p2f::sim::StageKind::consolidation);
  CHECK(s.stages[1].walls.faces[p2f::z_max].mode == p2f::dem::WallMode::stress);
  CHECK(s.stages[1].walls.faces[p2f::z_max].target_stress == 1e4);
  CHECK(s.stages[1].pressure[p2f::z_max].imposed_pressure);
  CHECK_FALSE(s.stages[1].pressure[p2f::z_min].imposed_pressure);
  CHECK(s.stages[1].load == 5e3);
  CHECK(s.stages[1].duration == Approx(0.02));
  CHECK(s.stages[2].kind == p2f::sim::StageKind::permeameter);
  // The resolved YAML reads back to the same stages.
  const Scenario again = parse_scenario(s.resolved_yaml, "<resolved>");
  REQUIRE(again.stages.size() == 3);
  CHECK(again.stages[1].pressure[p2f::z_max].imposed_pressure);
  CHECK(again.stages[1].load == 5e3);
}

TEST_CASE("config: stage errors name the stage, key and rule", "[config][stages]") {
  CHECK(error_of("stages:\n  wet:\n    kind: flow\n") ==
        "case.yaml:2:3: stages.wet.duration = 0 (a coupled stage needs a duration > 0)");
  CHECK_THAT(error_of("stages:\n  wet:\n    kind: flow\n    duraton: 1 s\n"),
             Catch::Contains("stages.wet.duraton (unknown key; did you mean 'duration'?)"));
  CHECK_THAT(error_of("stages:\n  wet:\n    kind: flood\n"), Catch::Contains("stages.wet.kind"));
  CHECK_THAT(error_of("stages:\n  s:\n    walls:\n      z_top: {mode: stress}\n"),
             Catch::Contains("stages.s.walls.z_top (unknown key"));
}

TEST_CASE("config: flow stages read face flows and a point injection, and refuse a face with both",
          "[config][stages]") {
  const Scenario s = parse_scenario(
      "stages:\n  wet:\n    kind: flow\n    duration: 1 ms\n    pressure:\n      z_max: 0 Pa\n"
      "    flux:\n      z_min: 2e-9 m^3/s\n    injection: {position: [0.5, 0.25, 0.75], rate: 1e-8 m^3/s}\n",
      "case.yaml");
  REQUIRE(s.stages.size() == 1);
  CHECK(s.stages[0].flux[p2f::z_min] == 2e-9);
  CHECK(s.stages[0].flux[p2f::z_max] == 0.0);
  CHECK(s.stages[0].injection_rate == 1e-8);
  CHECK(s.stages[0].injection_position == p2f::Vec3(0.5, 0.25, 0.75));
  const Scenario again = parse_scenario(s.resolved_yaml, "<resolved>");
  CHECK(again.stages[0].flux[p2f::z_min] == 2e-9);
  CHECK(again.stages[0].injection_rate == 1e-8);
  CHECK_THAT(error_of("stages:\n  wet:\n    kind: flow\n    duration: 1 ms\n    pressure:\n      z_min: 1 kPa\n"
                      "    flux:\n      z_min: 1e-9\n"),
             Catch::Contains("stages.wet.flux.z_min = 1e-09 (the face also has a pressure"));
  CHECK_THAT(error_of("stages:\n  wet:\n    kind: flow\n    duration: 1 ms\n    injection: {position: [0.5, 2, 0.5], rate: 1}\n"),
             Catch::Contains("stages.wet.injection.position"));
  CHECK_THAT(error_of("stages:\n  wet:\n    kind: flow\n    duration: 1 ms\n    injection: {rate: 0}\n"),
             Catch::Contains("stages.wet.injection.rate = 0 (an injection needs a nonzero rate)"));
}
