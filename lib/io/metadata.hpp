#pragma once
/// \file What every output file records besides its data.

#include "core/provenance.hpp"

#include <string>

namespace p2f::io {

/// Stored under `/metadata` of every HDF5 file pore2field writes: string attributes `kind`,
/// `version`, `git_commit`, `command_line`, `date`, `host` and the scalar string dataset
/// `resolved_config`. Strings are stored as fixed-length UTF-8 and read back byte for byte
/// (they must not contain NUL characters).
struct FileMetadata {
  Provenance provenance;      ///< version, commit, command line, date, host.
  std::string resolved_config;  ///< YAML text of the resolved configuration (defaults filled in); may be empty.
  std::string kind;           ///< "packing", "results", "checkpoint" (set by the writer).
};

/// Reads `/metadata` of a pore2field HDF5 file (absent items stay empty). InputError when the
/// file does not exist, is not HDF5, or is not a pore2field file.
FileMetadata read_metadata(const std::string& path);

}  // namespace p2f::io
