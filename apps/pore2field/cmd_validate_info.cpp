#include "commands.hpp"

#include "config/scenario.hpp"
#include "io/results_file.hpp"

#include <fmt/format.h>

namespace p2f::app {

int validate(const ValidateOptions& o, const Context&) {
  const config::Scenario sc = config::load_scenario(o.config);
  if (o.print_resolved) {
    fmt::print("{}", sc.resolved_yaml);
  } else {
    fmt::print("{}: valid\n", o.config);
  }
  return 0;
}

int info(const InfoOptions& o, const Context&) {
  fmt::print("{}", io::describe_file(o.file));
  return 0;
}

}  // namespace p2f::app
