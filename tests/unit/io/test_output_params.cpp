#include "io/output_params.hpp"

#include "core/error.hpp"

#include <catch2/catch.hpp>

using p2f::io::OutputParams;

namespace {

std::string message_of(const OutputParams& p) {
  try {
    p.validate();
  } catch (const p2f::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("io: default output parameters are valid", "[io]") {
  CHECK_NOTHROW(OutputParams{}.validate());
  OutputParams p;
  p.directory = "results/run 1";
  p.name = "case_a.v2";
  CHECK_NOTHROW(p.validate());
}

TEST_CASE("io: an empty output directory is rejected naming the key", "[io]") {
  OutputParams p;
  p.directory = "";
  CHECK(message_of(p) == "output.directory = \"\" (must not be empty)");
}

TEST_CASE("io: the output name must be a plain non-empty file stem", "[io]") {
  OutputParams p;
  p.name = "";
  CHECK(message_of(p) == "output.name = \"\" (must not be empty)");
  p.name = "sub/run";
  CHECK(message_of(p) ==
        "output.name = sub/run (must be a plain file stem without '/'; put folders in "
        "output.directory)");
  p.name = ".hidden";
  CHECK(message_of(p) == "output.name = .hidden (must not start with '.')");
  p.name = "..";
  CHECK(message_of(p) == "output.name = .. (must not start with '.')");
  p.name = std::string("a\0b", 3);
  CHECK(message_of(p) == "output.name = a\\0b (must not contain a NUL character)");
}
