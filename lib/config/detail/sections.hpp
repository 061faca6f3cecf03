#pragma once
/// \file One reader per Params struct: reads the section's keys (named as the struct's fields),
/// rejects unknown keys, then runs the struct's validate() with the errors located in the file.
/// A new module's Params gets an overload here, defined in `<module>_sections.cpp`.

#include "config/detail/map_reader.hpp"
#include "dem/dem_params.hpp"
#include "io/output_params.hpp"
#include "packing/pack_params.hpp"
#include "particles/material.hpp"
#include "particles/loose_cloud.hpp"
#include "particles/psd.hpp"
#include "pfv/flow_params.hpp"
#include "pfv/permeameter_params.hpp"
#include "sim/run_settings.hpp"

namespace p2f::config::detail {

/// YAML section `psd` (docs/config.md).
void read_section(MapReader& r, particles::PsdParams& p);
/// YAML section `cloud` (docs/config.md).
void read_section(MapReader& r, particles::LooseCloudParams& p);
/// YAML section `material` (docs/config.md).
void read_section(MapReader& r, particles::Material& p);
/// YAML section `dem` (docs/config.md).
void read_section(MapReader& r, dem::DemParams& p);
/// YAML section `pack` (docs/config.md).
void read_section(MapReader& r, packing::PackParams& p);
/// YAML section `output` (docs/config.md).
void read_section(MapReader& r, io::OutputParams& p);
/// YAML sections `flow`, `permeameter`, `coupling`, `linear_solver` (docs/config.md).
void read_section(MapReader& r, pfv::FlowParams& p);
void read_section(MapReader& r, pfv::PermeameterParams& p);
void read_section(MapReader& r, sim::CouplingParams& p);
void read_section(MapReader& r, linalg::SolverParams& p);
/// YAML section `stages`: an ordered mapping, stage name -> settings (docs/config.md).
void read_stages(MapReader& r, std::vector<sim::StageParams>& stages);

}  // namespace p2f::config::detail
