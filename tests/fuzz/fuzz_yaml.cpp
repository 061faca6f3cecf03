// Fuzz target: any text handed to the scenario reader either gives a Scenario or an InputError.
// Anything else escaping (another exception, a crash, a sanitizer report, a hang) is a bug.
// A scenario that is accepted must also survive its own resolved YAML: reading it again gives
// the same resolved YAML (and any exception there is a bug too).

#include "config/scenario.hpp"
#include "core/error.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  p2f::config::Scenario scenario;
  try {
    scenario = p2f::config::parse_scenario(text, "<fuzz>");
  } catch (const p2f::InputError&) {
    return 0;
  }
  const p2f::config::Scenario again =
      p2f::config::parse_scenario(scenario.resolved_yaml, "<resolved>");
  if (again.resolved_yaml != scenario.resolved_yaml) std::abort();
  return 0;
}
