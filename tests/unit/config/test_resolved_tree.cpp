#include "config/detail/resolved_tree.hpp"

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <cstring>
#include <random>

using namespace p2f::config::detail;

TEST_CASE("config: number_text is the shortest text that reads back exactly", "[config]") {
  CHECK(number_text(0.1) == "0.1");
  CHECK(number_text(1e-3) == "0.001");
  CHECK(number_text(0.63e-3) == "0.00063");
  CHECK(number_text(2000.0) == "2000");
  CHECK(number_text(1e20) == "1e+20");
  CHECK(number_text(-0.0) == "-0");
  std::mt19937_64 rng(1);
  for (int i = 0; i < 10000; ++i) {
    double x;
    const std::uint64_t bits = rng();
    std::memcpy(&x, &bits, sizeof x);
    if (!std::isfinite(x)) continue;
    const std::string text = number_text(x);
    CHECK(std::strtod(text.c_str(), nullptr) == x);
    CHECK(text.size() <= 24);  // sign, 17 digits, point, exponent
  }
}

TEST_CASE("config: the resolved tree nests dotted paths and keeps sections together", "[config]") {
  ResolvedTree tree;
  tree.add({"psd.kind", {"bidisperse"}, false, false, "monodisperse | bidisperse"});
  tree.add({"cloud.n", {"2000"}, false, false, ""});
  tree.add({"psd.diameter", {"0.001"}, false, false, "[m]"});
  tree.add({"psd.sieve", {"0.001", "0.002"}, true, false, "[m]"});
  tree.add({"psd.empty", {}, true, false, ""});
  tree.add({"output.name", {"a: b"}, false, true, ""});
  CHECK(tree.key_paths() == std::vector<std::string>{"psd.kind", "cloud.n", "psd.diameter",
                                                     "psd.sieve", "psd.empty", "output.name"});
  CHECK(tree.yaml("header") ==
        "# header\n"
        "psd:\n"
        "  kind: bidisperse  # monodisperse | bidisperse\n"
        "  diameter: 0.001  # [m]\n"
        "  sieve: [0.001, 0.002]  # [m]\n"
        "  empty: []\n"
        "cloud:\n"
        "  n: 2000\n"
        "output:\n"
        "  name: \"a: b\"\n");
}

TEST_CASE("config: text settings are quoted so that they read back byte for byte", "[config]") {
  const std::string tricky[] = {
      "~",   "null",   "true",        "123",         "",    " lead", "a # b", "- x",
      "'q'", "\"dq\"", "caf\xC3\xA9", "back\\slash", "[x]", "{y}",   "*z",    "&w"};
  ResolvedTree tree;
  for (std::size_t i = 0; i < std::size(tricky); ++i) {
    tree.add({fmt::format("s.k{}", i), {tricky[i]}, false, true, ""});
  }
  const YAML::Node back = YAML::Load(tree.yaml());
  for (std::size_t i = 0; i < std::size(tricky); ++i) {
    INFO(tricky[i]);
    CHECK(back["s"][fmt::format("k{}", i)].Scalar() == tricky[i]);  // (fmt: GCC 12 -Wrestrict)
  }
}

TEST_CASE("config: an empty resolved tree is an empty mapping", "[config]") {
  const ResolvedTree tree;
  CHECK(YAML::Load(tree.yaml()).IsMap());
  CHECK(tree.key_paths().empty());
}
