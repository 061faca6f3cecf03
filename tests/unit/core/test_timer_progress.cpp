#include "core/progress.hpp"
#include "core/provenance.hpp"
#include "core/build_info.hpp"
#include "core/timer.hpp"

#include <catch2/catch.hpp>

#include <regex>
#include <thread>

using namespace p2f;

TEST_CASE("core: phase times accumulate by name in first-seen order", "[core]") {
  PhaseTimes t;
  t.add("read", 1.0);
  t.add("solve", 2.0);
  t.add("read", 0.5);
  REQUIRE(t.phases().size() == 2);
  CHECK(t.phases()[0].first == "read");
  CHECK(t.get("read") == 1.5);
  CHECK(t.get("absent") == 0.0);
  CHECK(t.total() == 3.5);
}

TEST_CASE("core: the progress line shows fraction, rate and ETA", "[core]") {
  Progress p("packing", 200, "steps", ProgressStyle::none);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  p.update(50);
  CHECK(p.rate() > 0);
  CHECK(p.eta_seconds() >= 0);
  const std::string line = p.line();
  CHECK_THAT(line, Catch::Contains("packing") && Catch::Contains("50/200") && Catch::Contains("25.0%") &&
                       Catch::Contains("ETA"));
  p.update(1000);  // clamped to the total
  CHECK_THAT(p.line(), Catch::Contains("200/200"));
}

TEST_CASE("core: the bar style draws a bar", "[core]") {
  Progress p("solve", 10, "it", ProgressStyle::bar);
  p.update(5);
  CHECK_THAT(p.line(), Catch::Contains("[###############...............]"));
  p.finish();
}

TEST_CASE("core: provenance records version, quoted command line and UTC date", "[core]") {
  const char* argv[] = {"pore2field", "run", "my case.yaml"};
  const Provenance p = Provenance::current(3, argv);
  CHECK(p.version == version());
  CHECK(p.command_line == "pore2field run 'my case.yaml'");
  CHECK(std::regex_match(p.date, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")));
  CHECK_FALSE(git_commit().empty());
  CHECK_FALSE(compiler().empty());
}

TEST_CASE("core: peak memory is reported", "[core]") { CHECK(peak_memory_bytes() > 0); }
