// Settings given outside the file (the command line's options): the same rules as in YAML,
// messages that name the option.
#include "config/scenario.hpp"
#include "core/error.hpp"

#include <catch2/catch.hpp>

using namespace p2f;
using config::Override;

namespace {

std::string error_of(const std::string& yaml, const std::vector<Override>& overrides) {
  try {
    config::parse_scenario(yaml, "case.yaml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

}  // namespace

TEST_CASE("config: an override sets a key the file does not have, creating its sections", "[config]") {
  const config::Scenario s = config::parse_scenario("", "pore2field perm",
                                                    {{"flow.viscosity", "2e-3", "--viscosity"},
                                                     {"stages.load.kind", "load", "perm"},
                                                     {"stages.load.packing", "a b: c.h5", "PACKING", true},
                                                     {"permeameter.axes", "[0, 2]", "--axis"}});
  CHECK(s.flow.viscosity == 2e-3);  // a plain number is SI, as in YAML
  REQUIRE(s.stages.size() == 1);
  CHECK(s.stages[0].kind == sim::StageKind::load);
  CHECK(s.stages[0].packing == "a b: c.h5");  // text: not read as YAML
  CHECK(s.permeameter.axes == std::vector<int>{0, 2});
  CHECK(s.resolved_yaml.find("viscosity: 0.002") != std::string::npos);
}

TEST_CASE("config: an override replaces the file's value and takes units like YAML", "[config]") {
  const std::string yaml = "flow:\n  viscosity: 1e-3\npermeameter:\n  pressure_drop: 5\n";
  const config::Scenario s =
      config::parse_scenario(yaml, "case.yaml", {{"permeameter.pressure_drop", "10 kPa", "--dp"}});
  CHECK(s.permeameter.pressure_drop == 1e4);
  CHECK(s.flow.viscosity == 1e-3);
}

TEST_CASE("config: a bad override names the option, the key, the value and the rule", "[config]") {
  CHECK(error_of("", {{"flow.viscosity", "-1", "--viscosity"}}) == "--viscosity: flow.viscosity = -1 (must be > 0)");
  CHECK(error_of("", {{"flow.viscosity", "1 m", "--viscosity"}}).rfind("--viscosity: flow.viscosity = 1 m (", 0) == 0);
  CHECK(error_of("", {{"flow.viscosty", "1", "--x"}}).rfind("--x: flow.viscosty (unknown key; did you mean 'viscosity'", 0) ==
        0);
  CHECK(error_of("", {{"permeameter.axes", "[0, 3]", "--axis"}}).rfind("--axis: permeameter.axes", 0) == 0);
  CHECK(error_of("flow: 3\n", {{"flow.viscosity", "1", "--viscosity"}}) ==
        "--viscosity: flow.viscosity = 1 (the scenario has no mapping there)");
  CHECK(error_of("", {{"flow.viscosity", "[1", "--viscosity"}}).rfind("--viscosity: flow.viscosity = [1 (malformed value", 0) ==
        0);
  // The file's own errors keep their line and column.
  CHECK(error_of("flow:\n  viscosity: -2\n", {{"permeameter.pressure_drop", "1", "--dp"}}) ==
        "case.yaml:2:14: flow.viscosity = -2 (must be > 0)");
}
