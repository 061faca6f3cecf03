#include "config/detail/map_reader.hpp"
#include "config/detail/yaml_document.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

using namespace p2f;
using namespace p2f::config::detail;
namespace units = p2f::units;

namespace {

enum class Colour { red, green, blue };

/// A Params-like struct exercising every reader function.
struct Demo {
  double length = 1e-3;    // [m]
  double ratio = 0.5;      // [-], in [0, 1]
  double porosity = 0.7;   // [-], in (0.5, 1)
  std::int64_t count = 3;  // >= 1
  std::uint64_t seed = 1;
  int small = 2;
  bool flag = true;
  std::string name = "demo";
  Colour colour = Colour::red;
  std::vector<double> sizes;          // [m]
  std::vector<double> fractions;      // [-]
  Vec3 aspect = Vec3(1.0, 1.0, 1.0);  // [-]
  Vec3 box = Vec3(1e-2, 1e-2, 1e-2);  // [m]
};

void read_demo(MapReader& r, Demo& d) {
  r.quantity("length", d.length, units::length, Positive{});
  r.number("ratio", d.ratio, InRange{0.0, 1.0});
  r.number("porosity", d.porosity, InOpenRange{0.5, 1.0});
  r.integer("count", d.count, AtLeast{1});
  r.integer("seed", d.seed);
  r.integer("small", d.small);
  r.boolean("flag", d.flag);
  r.string("name", d.name);
  r.enumeration("colour", d.colour,
                {{"red", Colour::red}, {"green", Colour::green}, {"blue", Colour::blue}});
  r.quantity_list("sizes", d.sizes, units::length, Positive{});
  r.number_list("fractions", d.fractions, InRange{0.0, 1.0});
  r.vec3("aspect", d.aspect, Positive{});
  r.vec3("box", d.box, units::length, Positive{});
  r.finish();
}

/// Reads `yaml`'s mapping `demo` (the whole text is `demo:` + the given lines).
Demo read(const std::string& body, ReadContext* out = nullptr) {
  const YamlDocument doc = parse_yaml("demo:\n" + body, "case.yaml");
  ReadContext context{"case.yaml", {}, {}};
  Demo d;
  MapReader root(doc.root, "", context);
  MapReader section = root.section("demo");
  read_demo(section, d);
  root.finish();
  if (out != nullptr) *out = context;
  return d;
}

std::string error_of(const std::string& body) {
  try {
    read(body);
  } catch (const InputError& e) {
    return e.what();
  }
  FAIL("expected an InputError for: " << body);
  return {};
}

}  // namespace

TEST_CASE("config: absent keys keep their defaults and are recorded", "[config]") {
  ReadContext context;
  const Demo d = read("  {}\n", &context);
  const Demo defaults;
  CHECK(d.length == defaults.length);
  CHECK(d.count == defaults.count);
  CHECK(d.name == defaults.name);
  CHECK(d.colour == Colour::red);
  CHECK(context.resolved.key_paths() ==
        std::vector<std::string>{"demo.length", "demo.ratio", "demo.porosity", "demo.count",
                                 "demo.seed", "demo.small", "demo.flag", "demo.name", "demo.colour",
                                 "demo.sizes", "demo.fractions", "demo.aspect", "demo.box"});
}

TEST_CASE("config: a null section means all defaults", "[config]") {
  const YamlDocument doc = parse_yaml("demo:\n# nothing yet\n", "case.yaml");
  ReadContext context{"case.yaml", {}, {}};
  Demo d;
  MapReader root(doc.root, "", context);
  MapReader section = root.section("demo");
  read_demo(section, d);
  root.finish();
  CHECK(d.ratio == 0.5);
}

TEST_CASE("config: a quantity accepts a plain SI number or a string with units", "[config]") {
  CHECK(read("  length: 0.5 mm\n").length == 5e-4);
  CHECK(read("  length: 5e-4\n").length == 5e-4);
  CHECK(read("  length: \"500 um\"\n").length == 5e-4);
  CHECK(read("  length: 0.63 mm\n").length == 0.63e-3);
  CHECK(read("  box: [1 cm, 2 cm, 0.03]\n").box == Vec3(1e-2, 2e-2, 3e-2));
}

TEST_CASE("config: a quantity with the wrong dimension names both dimensions", "[config]") {
  CHECK(error_of("  length: 3 kg\n") ==
        "case.yaml:2:11: demo.length = 3 kg (expected a length [m], got a mass [kg])");
  CHECK(error_of("  length: 3 kgg\n") ==
        "case.yaml:2:11: demo.length = 3 kgg (unknown unit 'kgg')");
  CHECK(error_of("  length: abc\n") ==
        "case.yaml:2:11: demo.length = abc (expected a length [m], e.g. '1 m')");
}

TEST_CASE("config: a non-finite number is rejected", "[config]") {
  CHECK(error_of("  length: .inf\n") == "case.yaml:2:11: demo.length = .inf (must be finite)");
  CHECK(error_of("  ratio: .nan\n") == "case.yaml:2:10: demo.ratio = .nan (must be finite)");
  CHECK(error_of("  ratio: -.Inf\n") == "case.yaml:2:10: demo.ratio = -.Inf (must be finite)");
  CHECK(error_of("  ratio: nan\n") == "case.yaml:2:10: demo.ratio = nan (must be finite)");
  CHECK(error_of("  length: inf mm\n") == "case.yaml:2:11: demo.length = inf mm (must be finite)");
  CHECK(error_of("  ratio: 1e999\n") == "case.yaml:2:10: demo.ratio = 1e999 (number out of range)");
}

TEST_CASE("config: a value outside its range names the rule", "[config]") {
  CHECK(error_of("  length: -1 mm\n") == "case.yaml:2:11: demo.length = -1 mm (must be > 0)");
  CHECK(error_of("  length: 0\n") == "case.yaml:2:11: demo.length = 0 (must be > 0)");
  CHECK(error_of("  ratio: 1.5\n") == "case.yaml:2:10: demo.ratio = 1.5 (must be in [0, 1])");
  CHECK(error_of("  porosity: 0.5\n") ==
        "case.yaml:2:13: demo.porosity = 0.5 (must be in (0.5, 1))");
  CHECK(error_of("  count: 0\n") == "case.yaml:2:10: demo.count = 0 (must be >= 1)");
  CHECK(read("  ratio: 0\n").ratio == 0.0);
  CHECK(read("  ratio: 1\n").ratio == 1.0);
}

TEST_CASE("config: a string where a number is expected is rejected", "[config]") {
  CHECK(error_of("  ratio: half\n") == "case.yaml:2:10: demo.ratio = half (expected a number)");
  CHECK(error_of("  ratio: 0.5 mm\n") ==
        "case.yaml:2:10: demo.ratio = 0.5 mm (expected a plain number (no unit))");
  CHECK(error_of("  ratio: [1]\n") ==
        "case.yaml:2:10: demo.ratio = [1] (expected a number, got a list)");
  CHECK(error_of("  ratio: {a: 1}\n") ==
        "case.yaml:2:10: demo.ratio = {...} (expected a number, got a mapping)");
}

TEST_CASE("config: a missing value names the key", "[config]") {
  CHECK(error_of("  ratio:\n") ==
        "case.yaml:2:3: demo.ratio = null (missing value; expected a number)");
  CHECK(error_of("  length: ~\n") ==
        "case.yaml:2:3: demo.length = null (missing value; expected a length [m], e.g. '1 m')");
}

TEST_CASE("config: booleans follow the YAML 1.2 core schema", "[config]") {
  CHECK_FALSE(read("  flag: false\n").flag);
  CHECK_FALSE(read("  flag: False\n").flag);
  CHECK_FALSE(read("  flag: FALSE\n").flag);
  CHECK(read("  flag: True\n").flag);
  for (const char* word : {"yes", "no", "on", "off", "y", "n", "1", "0"}) {
    INFO(word);
    CHECK(error_of(std::string("  flag: ") + word + "\n") ==
          std::string("case.yaml:2:9: demo.flag = ") + word + " (must be true or false)");
  }
  CHECK(error_of("  flag: \"true\"\n") ==
        "case.yaml:2:9: demo.flag = \"true\" (must be true or false, without quotes)");
}

TEST_CASE("config: integers must be decimal and within their type", "[config]") {
  CHECK(read("  count: 2000\n").count == 2000);
  CHECK(read("  count: +7\n").count == 7);
  CHECK(read("  seed: 18446744073709551615\n").seed == std::numeric_limits<std::uint64_t>::max());
  CHECK(error_of("  count: 2.5\n") == "case.yaml:2:10: demo.count = 2.5 (must be an integer)");
  CHECK(error_of("  count: 1e3\n") == "case.yaml:2:10: demo.count = 1e3 (must be an integer)");
  CHECK(error_of("  count: 0x10\n") == "case.yaml:2:10: demo.count = 0x10 (must be an integer)");
  CHECK(error_of("  count: 99999999999999999999\n") ==
        "case.yaml:2:10: demo.count = 99999999999999999999 (must be an integer in "
        "[-9223372036854775808, 9223372036854775807])");
  CHECK(error_of("  seed: -1\n") ==
        "case.yaml:2:9: demo.seed = -1 (must be an integer in [0, 18446744073709551615])");
  CHECK(
      error_of("  small: 3000000000\n") ==
      "case.yaml:2:10: demo.small = 3000000000 (must be an integer in [-2147483648, 2147483647])");
  CHECK(error_of("  count: --1\n") == "case.yaml:2:10: demo.count = --1 (must be an integer)");
}

TEST_CASE("config: strings must be printable UTF-8", "[config]") {
  CHECK(read("  name: caf\xC3\xA9\n").name == "caf\xC3\xA9");
  CHECK(read("  name: 123\n").name == "123");
  CHECK(read("  name: \"a: b # c\"\n").name == "a: b # c");
  CHECK(error_of("  name: \"a\\u0001b\"\n") ==
        "case.yaml:2:9: demo.name = \"a?b\" (must be printable UTF-8 text without control "
        "characters)");
  CHECK(error_of("  name: a\xFF\n") ==
        "case.yaml:2:9: demo.name = a\xFF (must be printable UTF-8 text without control "
        "characters)");
  CHECK(read("  name: \xF0\x9F\x98\x80\n").name == "\xF0\x9F\x98\x80");  // 4-byte sequence
  for (const char* bad : {"\xC0\x80", "\xED\xA0\x80", "a\xE2\x82", "\xC2\x85", "\x7F"}) {
    INFO(bad);  // overlong NUL, surrogate, truncated, C1 control, DEL
    CHECK_THAT(error_of(std::string("  name: \"") + bad + "\"\n"),
               Catch::EndsWith("(must be printable UTF-8 text without control characters)"));
  }
  CHECK(error_of("  name: [a]\n") ==
        "case.yaml:2:9: demo.name = [a] (expected a string, got a list)");
}

TEST_CASE("config: enumerations accept only their names and suggest the closest", "[config]") {
  CHECK(read("  colour: blue\n").colour == Colour::blue);
  CHECK(error_of("  colour: bleu\n") ==
        "case.yaml:2:11: demo.colour = bleu (must be one of red, green, blue; did you mean "
        "'blue'?)");
  CHECK(error_of("  colour: gre\n") ==
        "case.yaml:2:11: demo.colour = gre (must be one of red, green, blue; did you mean "
        "'green'?)");
  CHECK(error_of("  colour: purple\n") ==
        "case.yaml:2:11: demo.colour = purple (must be one of red, green, blue)");
  CHECK(error_of("  colour: Red\n") ==
        "case.yaml:2:11: demo.colour = Red (must be one of red, green, blue; did you mean 'red'?)");
}

TEST_CASE("config: lists read every element with units and locate a bad one", "[config]") {
  const Demo d = read("  sizes: [0.5 mm, 1 mm, 0.002]\n  fractions:\n    - 0.1\n    - 1\n");
  CHECK(d.sizes == std::vector<double>{5e-4, 1e-3, 2e-3});
  CHECK(d.fractions == std::vector<double>{0.1, 1.0});
  CHECK(read("  sizes: []\n").sizes.empty());
  CHECK(error_of("  sizes: [1 mm, 2 kg]\n") ==
        "case.yaml:2:17: demo.sizes[1] = 2 kg (expected a length [m], got a mass [kg])");
  CHECK(error_of("  fractions:\n    - 0.1\n    - 2\n") ==
        "case.yaml:4:7: demo.fractions[1] = 2 (must be in [0, 1])");
  CHECK(error_of("  sizes: 1 mm\n") ==
        "case.yaml:2:10: demo.sizes = 1 mm (expected a list of values in m, e.g. [1 m, 2 m])");
  CHECK(error_of("  fractions: 0.5\n") ==
        "case.yaml:2:14: demo.fractions = 0.5 (expected a list of numbers, e.g. [0.5, 1])");
  CHECK(error_of("  sizes: [[1]]\n") ==
        "case.yaml:2:11: demo.sizes[0] = [1] (expected a length [m], e.g. '1 m', got a list)");
}

TEST_CASE("config: a vec3 needs exactly three numbers", "[config]") {
  CHECK(read("  aspect: [1, 2, 3]\n").aspect == Vec3(1.0, 2.0, 3.0));
  CHECK(error_of("  aspect: [1, 2]\n") ==
        "case.yaml:2:11: demo.aspect = [1, 2] (expected a list of 3 numbers, e.g. [1, 1, 1])");
  CHECK(error_of("  aspect: [1, 2, 3, 4]\n") ==
        "case.yaml:2:11: demo.aspect = [1, 2, 3, 4] (expected a list of 3 numbers, e.g. [1, 1, "
        "1])");
  CHECK(error_of("  aspect: [1, 0, 1]\n") == "case.yaml:2:15: demo.aspect[1] = 0 (must be > 0)");
  CHECK(error_of("  box: 1 cm\n") ==
        "case.yaml:2:8: demo.box = 1 cm (expected a list of 3 values in m, e.g. [1 m, 1 m, 1 m])");
}

TEST_CASE("config: a scalar or a list where a mapping is expected is rejected", "[config]") {
  CHECK(error_of("  3\n") ==
        "case.yaml:2:3: demo = 3 (must be a mapping: one 'key: value' per line)");
  CHECK(error_of("  - a\n") ==
        "case.yaml:2:3: demo = [a] (must be a mapping: one 'key: value' per line)");
}

TEST_CASE("config: an unknown key is rejected with the closest key suggested", "[config]") {
  CHECK(error_of("  lenght: 1 mm\n") ==
        "case.yaml:2:3: demo.lenght (unknown key; did you mean 'length'?)");
  CHECK(error_of("  ratio: 0.1\n  Ratio: 0.2\n") ==
        "case.yaml:3:3: demo.Ratio (unknown key; did you mean 'ratio'?)");
  CHECK(error_of("  zzz: 1\n") ==
        "case.yaml:2:3: demo.zzz (unknown key; expected one of length, ratio, porosity, count, "
        "seed, small, flag, name, colour, sizes, fractions, aspect, box)");
}

TEST_CASE("config: a duplicate key is rejected with both lines", "[config]") {
  CHECK(error_of("  ratio: 0.1\n  count: 2\n  ratio: 0.2\n") ==
        "case.yaml:4:3: demo.ratio (duplicate key; first given at line 2)");
  CHECK(error_of("  {ratio: 0.1, ratio: 0.2}\n") ==
        "case.yaml:2:16: demo.ratio (duplicate key; first given at line 2)");
}

TEST_CASE("config: a key that is not a plain word is rejected", "[config]") {
  CHECK(error_of("  ? [a, b]\n  : 1\n") == "case.yaml:2:5: '[a, b]' (a key must be a plain word)");
  CHECK(error_of("  \"\": 1\n") == "case.yaml:2:3: '\"\"' (a key must be a plain word)");
}

TEST_CASE("config: check() locates a cross-field error at the key it names", "[config]") {
  const YamlDocument doc = parse_yaml("demo:\n  ratio: 0.9\n  count: 4\n", "case.yaml");
  ReadContext context{"case.yaml", {}, {}};
  MapReader root(doc.root, "", context);
  MapReader r = root.section("demo");
  Demo d;
  read_demo(r, d);
  root.finish();
  const auto rule = [](const char* key) {
    return [key] { throw input_error({}, key, "4", "must be < demo.ratio * 2"); };
  };
  CHECK_THROWS_WITH(r.check(rule("demo.count")),
                    "case.yaml:3:10: demo.count = 4 (must be < demo.ratio * 2)");
  CHECK_THROWS_WITH(r.check(rule("demo.sizes[2]")),  // absent key: the section's location
                    "case.yaml:1:1: demo.sizes[2] = 4 (must be < demo.ratio * 2)");
  CHECK_THROWS_WITH(r.check(rule("other.count")),
                    "case.yaml:1:1: other.count = 4 (must be < demo.ratio * 2)");
  CHECK_NOTHROW(r.check([] {}));
}

TEST_CASE("config: an absent section's errors name the file only", "[config]") {
  const YamlDocument doc = parse_yaml("", "case.yaml");
  ReadContext context{"case.yaml", {}, {}};
  MapReader root(doc.root, "", context);
  MapReader r = root.section("demo");
  Demo d;
  read_demo(r, d);
  root.finish();
  CHECK_FALSE(r.has("ratio"));
  CHECK(r.path() == "demo");
  CHECK_THROWS_WITH(r.check([] { throw input_error({}, "demo.ratio", "1", "rule"); }),
                    "case.yaml: demo.ratio = 1 (rule)");
}

TEST_CASE("config: long values are cut in messages", "[config]") {
  const std::string e = error_of("  ratio: " + std::string(500, 'x') + "\n");
  CHECK(e.size() < 120);
  CHECK(e.find("xxx...") != std::string::npos);
}

TEST_CASE("config: edit distance counts insertions, deletions and substitutions", "[config]") {
  CHECK(edit_distance("", "") == 0);
  CHECK(edit_distance("abc", "") == 3);
  CHECK(edit_distance("", "abc") == 3);
  CHECK(edit_distance("diamter", "diameter") == 1);
  CHECK(edit_distance("kitten", "sitting") == 3);
  CHECK(edit_distance("flaw", "lawn") == 2);
  CHECK(edit_distance("bleu", "blue") == 1);  // one transposition
  CHECK(edit_distance("ab", "ba") == 1);
  CHECK(edit_distance("ca", "abc") == 3);  // OSA, not unrestricted Damerau (2)
}

TEST_CASE("config: closest_match suggests only likely typos", "[config]") {
  const std::vector<std::string_view> keys{"kind", "diameter", "fine_mass_ratio", "n", "seed"};
  CHECK(closest_match("diamter", keys) == "diameter");
  CHECK(closest_match("DIAMETER", keys) == "diameter");
  CHECK(closest_match("seeds", keys) == "seed");
  CHECK(closest_match("fine_mass", keys) == "fine_mass_ratio");  // a prefix
  CHECK(closest_match("m", keys) == "n");
  CHECK(closest_match("porosity", keys).empty());
  CHECK(closest_match("kond", keys) == "kind");
  CHECK(closest_match("x", {}).empty());
}

TEST_CASE("config: a range describes its bounds in words", "[config]") {
  CHECK(Positive{}.describe() == "must be > 0");
  CHECK(NonNegative{}.describe() == "must be >= 0");
  CHECK(AtLeast{1}.describe() == "must be >= 1");
  CHECK(GreaterThan{0.5}.describe() == "must be > 0.5");
  CHECK(InRange{0, 1}.describe() == "must be in [0, 1]");
  CHECK(InOpenRange{0.5, 1}.describe() == "must be in (0.5, 1)");
  CHECK(AnyValue{}.describe().empty());
  CHECK(Range{-std::numeric_limits<double>::infinity(), 2.0, true, false}.describe() ==
        "must be < 2");
  CHECK_FALSE(Positive{}.contains(0.0));
  CHECK(Positive{}.contains(1e-300));
  CHECK_FALSE(InRange{0, 1}.contains(std::numeric_limits<double>::quiet_NaN()));
  CHECK(InRange{0, 1}.contains(1.0));
  CHECK_FALSE(InOpenRange{0, 1}.contains(1.0));
}

TEST_CASE("config: value_text shows how a node was written", "[config]") {
  CHECK(value_text(YAML::Load("abc")) == "abc");
  CHECK(value_text(YAML::Load("\"abc\"")) == "\"abc\"");
  CHECK(value_text(YAML::Load("[1, 2]")) == "[1, 2]");
  CHECK(value_text(YAML::Load("[[1], 2]")) == "[...]");
  CHECK(value_text(YAML::Load("{a: 1}")) == "{...}");
  CHECK(value_text(YAML::Load("~")) == "null");
  CHECK(value_text(YAML::Node()) == "null");
}

TEST_CASE("config: a recursive alias does not make the reader loop", "[config]") {
  CHECK(error_of("  &a {sizes: *a}\n") ==
        "case.yaml:2:3: demo.sizes = {...} (expected a list of values in m, e.g. [1 m, 2 m])");
}
