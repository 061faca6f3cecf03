#pragma once
/// \file One reader per Params struct: reads the section's keys (named as the struct's fields),
/// rejects unknown keys, then runs the struct's validate() with the errors located in the file.
/// A new module's Params gets an overload here, defined in `<module>_sections.cpp`.

#include "config/detail/map_reader.hpp"
#include "dem/dem_params.hpp"
#include "io/output_params.hpp"
#include "packing/packer.hpp"
#include "particles/material.hpp"
#include "particles/loose_cloud.hpp"
#include "particles/psd.hpp"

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

}  // namespace p2f::config::detail
