#pragma once
/// \file The scenario a `pore2field run case.yaml` executes, and the packer's configuration.
///
/// Top-level YAML keys (docs/config.md documents every key):
///   psd:    particles::PsdParams
///   cloud:  particles::LooseCloudParams
///   output: io::OutputParams

#include "io/output_params.hpp"
#include "particles/loose_cloud.hpp"
#include "particles/psd.hpp"

#include <string>

namespace p2f::config {

/// A scenario with every default filled in.
struct Scenario {
  particles::PsdParams psd;
  particles::LooseCloudParams cloud;
  io::OutputParams output;

  std::string source;         ///< File the scenario came from ("<string>" when parsed from text).
  std::string resolved_yaml;  ///< YAML of the whole resolved scenario (every key, SI values).
};

/// Reads and validates a scenario file. InputError "file:line:col: key = value (rule)" on the
/// first problem: malformed YAML, wrong type, value out of range, wrong unit, unknown key (with
/// the closest valid key suggested), unreadable file.
Scenario load_scenario(const std::string& path);

/// Same, from YAML text; `name` stands for the file name in messages.
Scenario parse_scenario(const std::string& yaml_text, const std::string& name);

}  // namespace p2f::config
