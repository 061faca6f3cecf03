#pragma once
/// \file What every pore2field HDF5 file has: root attributes `format` and `format_version`,
/// and the `/metadata` group (private to lib/io).
///
/// `/metadata` layout: string attributes `kind`, `version`, `git_commit`, `command_line`,
/// `date`, `host`; scalar string dataset `resolved_config` (a dataset, not an attribute, so
/// that a long configuration does not hit HDF5's 64 KiB attribute limit).

#include "io/detail/hdf5_data.hpp"
#include "io/detail/hdf5_handles.hpp"
#include "io/metadata.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

namespace p2f::io::detail {

/// Root `format` attribute of a packing file.
inline constexpr std::string_view packing_format = "pore2field-packing";
/// Root `format` attribute of a results file.
inline constexpr std::string_view results_format = "pore2field-results";
/// Root `format` attribute of a checkpoint file.
inline constexpr std::string_view checkpoint_format = "pore2field-checkpoint";
/// Root `format_version` attribute of packing and results files written by this version
/// (readers accept <= this).
inline constexpr std::int64_t format_version = 1;
/// Root `format_version` of checkpoints: 2 since the layout is the state structs'
/// descriptions (version 1 had hand-written groups and string-keyed extras); a checkpoint is
/// read only by the version that wrote it.
inline constexpr std::int64_t checkpoint_format_version = 2;

/// Writes the root attributes and `/metadata` (kind = "packing" for packing_format, ...).
void write_header(hid_t file, std::string_view format, const FileMetadata& meta,
                  std::int64_t version = format_version);
/// Reads `/metadata`; fields that are absent stay empty.
FileMetadata read_metadata(hid_t file);

/// Opens a user-supplied HDF5 file read-only. InputError "'x' (no such file)",
/// "'x' is not an HDF5 file", or "x: <HDF5 message>" when it cannot be opened.
Handle open_user_file(const std::string& path);

/// The root `format` attribute. InputError naming the file when it is missing, does not start
/// with "pore2field-", or `format_version` is missing or newer than this reader (for
/// checkpoints: other than checkpoint_format_version).
std::string pore2field_format(hid_t file, const std::string& path);

/// The dataset `name` of a user file (`path`, for messages), of type class `cls` (H5T_FLOAT,
/// H5T_INTEGER, H5T_STRING). InputError "path: 'name' (missing dataset)" or "path: name =
/// integer data (must be a floating-point dataset)" otherwise.
DatasetInfo require_dataset(hid_t file, const std::string& path, const std::string& name,
                            H5T_class_t cls);
/// InputError "path: name = shape (2) (must have shape (3)`reason`)" unless `info` has shape
/// `expected`.
void require_shape(const std::string& path, const std::string& name, const DatasetInfo& info,
                   const Shape& expected, std::string_view reason);

/// Calls `f()`; an Hdf5Error escaping from it becomes an InputError "path: message" (a user
/// file that HDF5 cannot read is bad input).
template <class F>
decltype(auto) reading_user_file(const std::string& path, F&& f) {
  try {
    return std::forward<F>(f)();
  } catch (const Hdf5Error& e) {
    throw InputError(path + ": " + e.what());
  }
}

}  // namespace p2f::io::detail
