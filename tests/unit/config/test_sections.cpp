// The section readers (config/detail/sections.hpp) and the validate() rules they run.

#include "config/detail/sections.hpp"
#include "config/detail/yaml_document.hpp"
#include "config/scenario.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

using namespace p2f;
using namespace p2f::config;
using p2f::particles::LooseCloudParams;
using p2f::particles::PsdKind;
using p2f::particles::PsdParams;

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

template <class Params>
std::string validate_error(const Params& p) {
  try {
    p.validate();
  } catch (const InputError& e) {
    return e.what();
  }
  FAIL("expected validate() to throw");
  return {};
}

}  // namespace

TEST_CASE("config: the default Params are valid", "[config]") {
  CHECK_NOTHROW(PsdParams{}.validate());
  CHECK_NOTHROW(LooseCloudParams{}.validate());
  PsdParams bi;
  bi.kind = PsdKind::bidisperse;
  CHECK_NOTHROW(bi.validate());
}

TEST_CASE("config: psd diameters must be finite and positive", "[config]") {
  PsdParams p;
  p.diameter = -1e-3;
  CHECK(validate_error(p) == "psd.diameter = -0.001 (must be > 0)");
  p.diameter = std::numeric_limits<double>::infinity();
  CHECK(validate_error(p) == "psd.diameter = inf (must be finite)");
  p = PsdParams{};
  p.coarse_diameter_max = 0.0;
  CHECK(validate_error(p) == "psd.coarse_diameter_max = 0 (must be > 0)");
  p = PsdParams{};
  p.fine_diameter_min = std::nan("");
  CHECK(validate_error(p) == "psd.fine_diameter_min = nan (must be finite)");
}

TEST_CASE("config: each psd class needs min <= max", "[config]") {
  CHECK(error_of("psd:\n  fine_diameter_min: 0.7 mm\n") ==
        "case.yaml:2:22: psd.fine_diameter_min = 0.0007 (must be <= psd.fine_diameter_max = "
        "0.00063)");
  CHECK(error_of("psd:\n  coarse_diameter_max: 2 mm\n") ==
        "case.yaml:1:1: psd.coarse_diameter_min = 0.0028 (must be <= psd.coarse_diameter_max = "
        "0.002)");
  CHECK_NOTHROW(parse_scenario("psd:\n  fine_diameter_min: 0.63 mm\n", "case.yaml"));
}

TEST_CASE("config: bidisperse classes must not overlap", "[config]") {
  CHECK(error_of("psd:\n  kind: bidisperse\n  fine_diameter_max: 3 mm\n") ==
        "case.yaml:3:22: psd.fine_diameter_max = 0.003 (must be <= psd.coarse_diameter_min = "
        "0.0028: the fine and coarse classes must not overlap)");
  // The same ranges are fine for a monodisperse PSD, which does not use them.
  CHECK_NOTHROW(parse_scenario("psd:\n  fine_diameter_max: 3 mm\n", "case.yaml"));
}

TEST_CASE("config: the fine mass ratio must be in [0, 1]", "[config]") {
  PsdParams p;
  p.fine_mass_ratio = 1.5;
  CHECK(validate_error(p) == "psd.fine_mass_ratio = 1.5 (must be in [0, 1])");
  p.fine_mass_ratio = std::nan("");
  CHECK(validate_error(p) == "psd.fine_mass_ratio = nan (must be in [0, 1])");
  CHECK(error_of("psd:\n  fine_mass_ratio: -0.1\n") ==
        "case.yaml:2:20: psd.fine_mass_ratio = -0.1 (must be in [0, 1])");
}

TEST_CASE("config: a sieve PSD needs a curve of at least two points", "[config]") {
  CHECK(error_of("psd:\n  kind: sieve\n") ==
        "case.yaml:1:1: psd.sieve_diameters = [] (must have at least 2 values when psd.kind = "
        "sieve)");
  CHECK(error_of("psd:\n  kind: sieve\n  sieve_diameters: [1 mm]\n  sieve_passing: [1]\n") ==
        "case.yaml:3:20: psd.sieve_diameters = [0.001] (must have at least 2 values when "
        "psd.kind = sieve)");
  CHECK(error_of("psd:\n  sieve_diameters: [1 mm]\n") ==
        "case.yaml:2:20: psd.sieve_diameters = [0.001] (must have at least 2 values (or none))");
}

TEST_CASE("config: the sieve lists must have the same length", "[config]") {
  CHECK(error_of("psd:\n  kind: sieve\n  sieve_diameters: [1 mm, 2 mm, 3 mm]\n"
                 "  sieve_passing: [0, 1]\n") ==
        "case.yaml:4:18: psd.sieve_passing = [0, 1] (must have as many values as "
        "psd.sieve_diameters (3))");
}

TEST_CASE("config: sieve diameters must be strictly increasing", "[config]") {
  CHECK(error_of("psd:\n  kind: sieve\n  sieve_diameters: [1 mm, 2 mm, 2 mm]\n"
                 "  sieve_passing: [0, 0.5, 1]\n") ==
        "case.yaml:3:20: psd.sieve_diameters[2] = 0.002 (must be > psd.sieve_diameters[1] = "
        "0.002: the sieve diameters must be strictly increasing)");
  PsdParams p;
  p.kind = PsdKind::sieve;
  p.sieve_diameters = {1e-3, -2e-3};
  p.sieve_passing = {0.0, 1.0};
  CHECK(validate_error(p) == "psd.sieve_diameters[1] = -0.002 (must be > 0)");
}

TEST_CASE("config: sieve passing must be a non-decreasing fraction ending at 1", "[config]") {
  const std::string head = "psd:\n  kind: sieve\n  sieve_diameters: [1 mm, 2 mm, 3 mm]\n";
  CHECK(error_of(head + "  sieve_passing: [0, 0.6, 0.5]\n") ==
        "case.yaml:4:18: psd.sieve_passing[2] = 0.5 (must be >= psd.sieve_passing[1] = 0.6: a "
        "cumulative curve cannot decrease)");
  CHECK(error_of(head + "  sieve_passing: [0, 0.5, 0.9]\n") ==
        "case.yaml:4:18: psd.sieve_passing[2] = 0.9 (the last value must be 1: every grain "
        "passes the largest sieve)");
  CHECK(error_of(head + "  sieve_passing: [0, 0.5, 1.5]\n") ==
        "case.yaml:4:27: psd.sieve_passing[2] = 1.5 (must be in [0, 1])");
  CHECK(error_of(head + "  sieve_passing: [1, 1, 1]\n") ==
        "case.yaml:4:18: psd.sieve_passing[0] = 1 (must be < 1: some mass must lie between the "
        "smallest and the largest sieve)");
  const Scenario s = parse_scenario(head + "  sieve_passing: [0.1, 0.1, 1]\n", "case.yaml");
  CHECK(s.psd.sieve_passing == std::vector<double>{0.1, 0.1, 1.0});
}

TEST_CASE("config: cloud rules: n >= 1, porosity in (0.5, 1), positive aspect", "[config]") {
  LooseCloudParams c;
  c.n = 0;
  CHECK(validate_error(c) == "cloud.n = 0 (must be >= 1)");
  c = LooseCloudParams{};
  c.porosity = 1.0;
  CHECK(validate_error(c) == "cloud.porosity = 1 (must be in (0.5, 1))");
  c.porosity = 0.5;
  CHECK(validate_error(c) == "cloud.porosity = 0.5 (must be in (0.5, 1))");
  c = LooseCloudParams{};
  c.aspect = Vec3(1.0, -1.0, 1.0);
  CHECK(validate_error(c) == "cloud.aspect[1] = -1 (must be finite and > 0)");
  c.aspect = Vec3(1.0, 1.0, std::numeric_limits<double>::infinity());
  CHECK(validate_error(c) == "cloud.aspect[2] = inf (must be finite and > 0)");
  CHECK(error_of("cloud:\n  aspect: [1, 1, 0]\n") ==
        "case.yaml:2:18: cloud.aspect[2] = 0 (must be > 0)");
}

TEST_CASE("config: output rules come from io::OutputParams::validate located in the file",
          "[config]") {
  CHECK(error_of("output:\n  name: a/b\n") ==
        "case.yaml:2:9: output.name = a/b (must be a plain file stem without '/'; put folders "
        "in output.directory)");
  CHECK(error_of("output:\n  directory: \"\"\n") ==
        "case.yaml:2:14: output.directory = \"\" (must not be empty)");
}

TEST_CASE("config: a section reader can be used on its own", "[config]") {
  const detail::YamlDocument doc = detail::parse_yaml("n: 5\nseed: 9\n", "cloud.yaml");
  detail::ReadContext context{"cloud.yaml", {}, {}};
  detail::MapReader r(doc.root, "cloud", context);
  LooseCloudParams c;
  detail::read_section(r, c);
  CHECK(c.n == 5);
  CHECK(c.seed == 9);
  CHECK(context.resolved.key_paths() ==
        std::vector<std::string>{"cloud.n", "cloud.porosity", "cloud.aspect", "cloud.seed", "cloud.periodic"});
}
