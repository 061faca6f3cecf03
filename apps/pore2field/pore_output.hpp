#pragma once
/// \file Output files of `pore2field perm -o`: pressures and fluxes for ParaView.

#include "commands.hpp"
#include "io/results_file.hpp"
#include "particles/packing.hpp"
#include "pfv/permeability.hpp"

#include <string>

namespace p2f::app {

/// Pore mesh of the report as tetrahedra for visualisation: sphere centres, and for each
/// boundary cell its wall vertices placed at the projection of the cell's sphere centroid on
/// the wall.
io::PoreFrame pore_frame(const particles::Packing& packing, const pfv::PermeabilityReport& r);

/// Writes one frame (spheres; pores with pressure per axis, void volume, isolated flag;
/// throats with conductance and flux per axis) to `path` and its .xdmf.
/// `options_yaml` (the resolved options of the command) is stored as the file's configuration.
void write_permeability_output(const std::string& path, const particles::Packing& packing,
                               const pfv::PermeabilityReport& r, const std::string& options_yaml,
                               const Context& ctx);

}  // namespace p2f::app
