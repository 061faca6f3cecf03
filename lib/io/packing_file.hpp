#pragma once
/// \file Packing files: HDF5 (with a ParaView .xdmf beside it) and `x y z r` text.
///
/// HDF5 layout (all lengths in m, `units` attribute on each dataset):
///   /box/lo, /box/hi            (3) float64
///   /spheres/id                 (N) int64
///   /spheres/position           (N,3) float64
///   /spheres/radius             (N) float64
///   /psd  attributes kind, fine_mass_ratio, homothety; datasets diameters, passing
///   /porosity attributes: porosity (computed), target_porosity
///   /history/<column>           (optional) generation history, one dataset per column
///   /metadata                   provenance attributes + resolved_config
/// Root attributes: format = "pore2field-packing", format_version = 1.

#include "io/metadata.hpp"
#include "particles/packing.hpp"

#include <map>
#include <string>
#include <vector>

namespace p2f::io {

/// Optional generation history of a packing (step, porosity, friction, ...), column-wise.
using History = std::map<std::string, std::vector<double>>;

/// Writes the packing atomically to `path` (.h5) and a companion `<stem>.xdmf` for ParaView.
void write_packing(const std::string& path, const particles::Packing& packing,
                   const FileMetadata& meta, const History& history = {});

/// Reads a packing written by write_packing(). InputError naming the file and the missing or
/// malformed item when it is not a pore2field packing.
particles::Packing read_packing(const std::string& path, History* history = nullptr);

/// Reads `x y z r` text: one sphere per line (extra columns ignored), `#` comments, optional
/// `# box xmin ymin zmin xmax ymax zmax` line (else the bounding box of the spheres).
/// InputError with `file:line:col` on a malformed or non-finite number, r <= 0, or no sphere.
particles::Packing read_packing_text(const std::string& path);
/// Same, from a string; `name` is used in messages.
particles::Packing parse_packing_text(const std::string& text, const std::string& name);

/// Writes `x y z r` text with a `# box` line, atomically. Numbers with 17 significant digits
/// so that a round trip is exact.
void write_packing_text(const std::string& path, const particles::Packing& packing);

/// Reads a packing from HDF5 or text, chosen by content (HDF5 signature), not extension.
particles::Packing read_packing_any(const std::string& path);

}  // namespace p2f::io
