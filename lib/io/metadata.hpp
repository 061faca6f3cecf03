#pragma once
/// \file What every output file records besides its data.

#include "core/provenance.hpp"

#include <string>

namespace p2f::io {

/// Stored as attributes/datasets under `/metadata` of every HDF5 file pore2field writes.
struct FileMetadata {
  Provenance provenance;      ///< version, commit, command line, date, host.
  std::string resolved_config;  ///< YAML text of the resolved configuration (defaults filled in); may be empty.
  std::string kind;           ///< "packing", "results", "checkpoint" (set by the writer).
};

}  // namespace p2f::io
