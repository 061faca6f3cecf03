#pragma once
/// \file XDMF 3 companions of pore2field HDF5 files, for ParaView's Xdmf3 reader (private).
///
/// The document is built from what the HDF5 file holds, so it only references datasets that
/// exist, with their actual dimensions and number types. Spheres are a Polyvertex grid (one
/// vertex cell per sphere) with Node attributes; pores are a Tetrahedron grid with Cell
/// attributes; a results file is a Temporal collection of one Spatial collection per frame.

#include "io/detail/hdf5_handles.hpp"

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace p2f::io::detail {

/// Name of the dataset holding the vertex-cell connectivity 0 .. n-1 of n points.
std::string polyvertex_dataset(std::size_t n);

/// Writes `polyvertex_dataset(n)` (int64, shape (n)) unless it exists. ParaView's Xdmf3 reader
/// builds one cell per connectivity entry, so a Polyvertex topology without this data would
/// show points but no cells. Files share one such dataset per distinct particle count.
void ensure_polyvertex(hid_t file, std::size_t n);

/// The XDMF document for `file` whose root `format` is `format` (packing or results format);
/// `h5_reference` is how the XDMF file refers to the HDF5 file (a relative path). InputError
/// for another format.
std::string xdmf_document(hid_t file, std::string_view format, const std::string& h5_reference);

/// `<stem>.xdmf` beside `h5_path`. InputError when `h5_path` itself ends in .xdmf (the
/// companion would replace the data).
std::string companion_xdmf_path(const std::string& h5_path);

/// How an XDMF file at `xdmf_path` refers to `h5_path`: the path relative to the XDMF file's
/// folder (just the file name when both lie side by side), so the pair can be moved together.
std::string relative_reference(const std::string& h5_path, const std::string& xdmf_path);

/// Frame groups of a results file ("/frames/000000", ...) in increasing frame number.
std::vector<std::string> frame_groups(hid_t file);

}  // namespace p2f::io::detail
