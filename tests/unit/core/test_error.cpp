#include "core/error.hpp"

#include <catch2/catch.hpp>

using namespace p2f;

TEST_CASE("core: input errors read file:line:col: key = value (rule)", "[core]") {
  const InputError e = input_error({"case.yaml", 12, 5}, "dem.time_step", "-1e-05", "must be > 0");
  CHECK(std::string(e.what()) == "case.yaml:12:5: dem.time_step = -1e-05 (must be > 0)");
  CHECK(e.exit_code() == 2);
}

TEST_CASE("core: a location prints only what is known", "[core]") {
  CHECK(SourceLocation{"a.txt", 3, 0}.str() == "a.txt:3");
  CHECK(SourceLocation{"a.txt", 0, 0}.str() == "a.txt");
  CHECK(std::string(input_error({}, "psd.kind", "foo", "must be one of a, b").what()) ==
        "psd.kind = foo (must be one of a, b)");
  CHECK(std::string(input_error({"f", 1, 2}, "", "", "empty document").what()) == "f:1:2: empty document");
}

TEST_CASE("core: run errors exit with 1 and statuses carry their code", "[core]") {
  CHECK(RunError("x").exit_code() == 1);
  const Status s = Status::failure(StatusCode::singular, "cluster 3 has no pressure boundary");
  CHECK_FALSE(s.ok());
  CHECK(to_string(s.code) == "singular");
  CHECK(Status::success().ok());
}
