#pragma once
/// \file The scenario a `pore2field run case.yaml` executes, and the packer's configuration.
///
/// Top-level YAML keys (docs/config.md documents every key):
///   psd:    particles::PsdParams
///   cloud:  particles::LooseCloudParams
///   material: particles::Material
///   dem:    dem::DemParams
///   pack:   packing::PackParams
///   flow, permeameter, coupling, linear_solver: the fluid (pfv, sim, linalg Params)
///   stages: sim::StageParams per stage name, in file order
///   output: io::OutputParams

#include "core/error.hpp"
#include "dem/dem_params.hpp"
#include "io/output_params.hpp"
#include "packing/pack_params.hpp"
#include "particles/material.hpp"
#include "particles/loose_cloud.hpp"
#include "particles/psd.hpp"
#include "sim/run_settings.hpp"

#include <string>
#include <vector>

namespace p2f::config {

/// A scenario with every default filled in: the run's settings (sim::RunSettings: psd, cloud,
/// material, dem, pack, flow, permeameter, coupling, linear_solver, stages, output) and where
/// they came from.
struct Scenario : sim::RunSettings {
  std::string source;         ///< File the scenario came from ("<string>" when parsed from text).
  std::string resolved_yaml;  ///< YAML of the whole resolved scenario (every key, SI values).
};

/// One setting given outside the file, e.g. by a command-line option: `key` is the full path
/// ("flow.viscosity", "stages.load.packing"), `value` is read as YAML would read it there (a
/// plain number is SI, "1e-3 Pa*s" has its unit, "[0, 1]" is a list) unless `text`, and the
/// messages name `origin` ("--viscosity") instead of a line of the file. An override replaces
/// the file's value; mappings on its path are created.
struct Override {
  std::string key;
  std::string value;
  std::string origin;
  bool text = false;  ///< Take `value` as one string (a file name), not as YAML.
};

/// Reads and validates a scenario file. InputError "file:line:col: key = value (rule)" on the
/// first problem: malformed YAML, wrong type, value out of range, wrong unit, unknown key (with
/// the closest valid key suggested), unreadable file.
/// `overrides` are applied in order before anything is read.
Scenario load_scenario(const std::string& path, const std::vector<Override>& overrides = {});

/// Same, from YAML text; `name` stands for the file name in messages.
Scenario parse_scenario(const std::string& yaml_text, const std::string& name,
                        const std::vector<Override>& overrides = {});

/// Full key path of every setting in `scenario.resolved_yaml` ("psd.kind", "psd.diameter", ...,
/// "output.write_text"), in file order. Every path is documented in docs/config.md (a test
/// checks it).
std::vector<std::string> resolved_key_paths(const Scenario& scenario);

}  // namespace p2f::config
