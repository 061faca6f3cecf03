// Inputs that tests/fuzz/fuzz_yaml found to crash or hang, each kept as a named minimal case
// (scripts/fuzz fuzz_yaml). Each must give an InputError, quickly, and nothing else.

#include "config/scenario.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace p2f;
using namespace p2f::config;

namespace {

std::string error_of(const std::string& yaml) {
  try {
    parse_scenario(yaml, "<fuzz>");
  } catch (const InputError& e) {
    return e.what();
  }
  FAIL("expected an InputError");
  return {};
}

}  // namespace

TEST_CASE("config: a document starting with ',' is an error, not an endless loop", "[config]") {
  // yaml-cpp 0.7's LoadAll returned empty documents forever (timeout-10f3848d..., 1 GB RSS).
  const std::string found("\x2c\0\0\0\0\0\0\0:\n  write_text: yes\n  name: \"i0001\"\n", 44);
  CHECK(error_of(found) == "<fuzz>:1:1: malformed YAML: unexpected ','");
  CHECK(error_of(",") == "<fuzz>:1:1: malformed YAML: unexpected ','");
  CHECK(error_of("# comment\n  , x\n") == "<fuzz>:2:3: malformed YAML: unexpected ','");
  CHECK(error_of("---\n,\n") == "<fuzz>:2:1: malformed YAML: unexpected ','");
}
