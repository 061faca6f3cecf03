#pragma once
/// \file Packing files: HDF5 (with a ParaView .xdmf beside it) and `x y z r` text.
///
/// HDF5 layout (lengths in m; every dataset has a string attribute `units`, "1" when
/// dimensionless; float64 little-endian, int64 little-endian, fixed-length UTF-8 strings;
/// HDF5 1.10 format, arrays in Fletcher-32 checksummed chunks):
///   /box/lo, /box/hi            (3) float64 [m]
///   /spheres/id                 (N) int64 [1]
///   /spheres/position           (N,3) float64 [m]
///   /spheres/radius             (N) float64 [m]
///   /psd  attributes kind (string), fine_mass_ratio, homothety (float64);
///         datasets diameters (K) [m], passing (K) [1]
///   /porosity attributes: porosity (computed by particles::porosity), target_porosity
///   /history/<column>           (optional) (R) float64, units "unspecified" (a History has none)
///   /metadata                   provenance attributes + resolved_config (see metadata.hpp)
///   /xdmf/polyvertex_<N>        (N) int64 [1]: 0 .. N-1, the vertex cells the .xdmf uses
/// Root attributes: format = "pore2field-packing", format_version = 1 (int64).
///
/// A stored packing obeys: N >= 1; box finite with lo < hi and finite edges; positions finite;
/// radii finite and > 0; ids in [0, 2^63 - 2] and unique. The writer refuses, and the reader
/// rejects, anything else.

#include "io/metadata.hpp"
#include "particles/packing.hpp"

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace p2f::io {

/// Optional generation history of a packing (step, porosity, friction, ...), column-wise:
/// every column has one value per recorded step, so all columns have the same length.
using History = std::map<std::string, std::vector<double>>;

/// Writes the packing atomically to `path` (.h5) and then a companion `<stem>.xdmf` for
/// ParaView. InputError (naming `path`, the dataset and the rule) when the packing breaks a rule
/// above or `path` ends in .xdmf; RunError when a history column name is empty, ".", or has a
/// '/', when history columns differ in length, or when HDF5 fails. `meta.kind` is set to
/// "packing". Bit-exact: read_packing() returns the same doubles, ids and strings.
void write_packing(const std::string& path, const particles::Packing& packing,
                   const FileMetadata& meta, const History& history = {});

/// Reads a packing written by write_packing(): box, spheres (ids kept, density 0), PSD and
/// target porosity (both optional in the file), and, when `history` is given, the history.
/// InputError naming the file and the missing or malformed item when it is not a pore2field
/// packing: missing file, not HDF5 ("'x.h5' is not an HDF5 file"), no or wrong `format`,
/// missing dataset, wrong type or shape ("x.h5: /spheres/radius = shape (2) (must have shape
/// (3), ...)"), or a value breaking a rule ("x.h5: /spheres/radius[1] = -0.001 (must be finite
/// and > 0)"). HDF5's own messages are part of the InputError when HDF5 cannot read the file.
particles::Packing read_packing(const std::string& path, History* history = nullptr);

/// Reads `x y z r` text [m] (or a LAMMPS / LIGGGHTS dump, see parse_lammps_dump()): one sphere per line (extra columns ignored), `#` comments (a word
/// starting with '#' ends the line), blank lines, optional
/// `# box xmin ymin zmin xmax ymax zmax` line (exactly 6 numbers, lo < hi, at most one),
/// else the bounding box of the spheres (min over c - r, max over c + r). Numbers are parsed
/// locale-independently (std::from_chars; a leading '+' is accepted, hexadecimal is not).
/// InputError with `file:line:col` (col: 1-based byte column of the offending token) on a
/// missing column, a malformed, out-of-range or non-finite number, r <= 0, a malformed box
/// line, no sphere, or a degenerate bounding box, e.g.
/// `spheres.txt:7:15: r = -0.001 (must be > 0)`. Ids are 0 .. N-1; psd.kind = "imported".
particles::Packing read_packing_text(const std::string& path);
/// Same, from a string; `name` is used in messages. Reads Yade's text export too: a
/// `#format x_y_z_r` (`_matId`, `_attrs`: extra columns) or `#format id_x_y_z_r_matId` (the
/// body id first) line before the spheres. Without a box line the box is inferred: a warning
/// says so and Packing::box_inferred is set.
particles::Packing parse_packing_text(const std::string& text, const std::string& name);

/// True when `text` is a LAMMPS / LIGGGHTS text dump (it starts with `ITEM: TIMESTEP`);
/// read_packing_text() then reads it with parse_lammps_dump().
bool is_lammps_dump(std::string_view text);

/// Reads a LAMMPS / LIGGGHTS text dump (`dump ... custom ...`): the orthogonal box of
/// `ITEM: BOX BOUNDS` (a triclinic one is refused) and the spheres of `ITEM: ATOMS` by their
/// named columns: x y z (or xu yu zu, or xs ys zs scaled by the box) and radius (or diameter),
/// other columns ignored; of several snapshots, the last. InputError with `file:line:col` on a
/// malformed section, a missing column, a count that does not match NUMBER OF ATOMS or an
/// incomplete last snapshot.
particles::Packing parse_lammps_dump(const std::string& text, const std::string& name);

/// Writes `x y z r` text with a `# box` line, atomically. Numbers with 17 significant digits
/// so that a round trip is exact (ids, PSD and history are not part of the text format).
/// InputError when the packing breaks a rule of stored packings.
void write_packing_text(const std::string& path, const particles::Packing& packing);

/// Reads a packing from HDF5 or text, chosen by content (the 8-byte HDF5 signature at the start
/// of the file), not extension.
particles::Packing read_packing_any(const std::string& path);

}  // namespace p2f::io
