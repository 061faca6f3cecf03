#pragma once
/// \file Results files: time series of particle and pore fields, with a ParaView .xdmf.
///
/// HDF5 layout:
///   /metadata                       provenance + resolved_config
///   /frames/<00000k>                attributes time [s], step
///       particles/position (N,3), radius (N), id (N), <field> (N) or (N,3)
///       pores/points (P,3), cells (C,4) int64, <field> (C) or (C,3)   (when the frame has pores)
///   every dataset carries a `units` attribute.
/// The file is written under a temporary name and renamed on finish(); if the writer is
/// destroyed without finish() (a failed run), what was written is kept as `<path>.partial` and
/// an existing file at `path` is left untouched.

#include "core/types.hpp"
#include "io/metadata.hpp"
#include "particles/particle_set.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace p2f::io {

/// A named per-item field: scalars (size n) or 3-vectors (size n).
struct Field {
  std::string name;
  std::string units;             ///< SI unit symbol, e.g. "Pa", "m/s", "1" for dimensionless.
  std::vector<double> scalars;   ///< Either this ...
  std::vector<Vec3> vectors;     ///< ... or this is filled.
};

/// Pore mesh and cell fields for one frame.
struct PoreFrame {
  std::vector<Vec3> points;                        ///< Vertex coordinates [m].
  std::vector<std::array<std::int64_t, 4>> cells;  ///< Tetrahedra (indices into points).
  std::vector<Field> cell_fields;                  ///< One value per cell.
};

/// Writes frames one by one.
class ResultsWriter {
 public:
  ResultsWriter(std::string path, const FileMetadata& meta);
  ~ResultsWriter();
  ResultsWriter(const ResultsWriter&) = delete;
  ResultsWriter& operator=(const ResultsWriter&) = delete;

  /// Appends a frame: time [s], step, particle positions/radii/ids/velocities from `particles`
  /// plus `particle_fields`, and optionally pores.
  void write_frame(double time, std::int64_t step, const particles::ParticleSet& particles,
                   const std::vector<Field>& particle_fields = {}, const PoreFrame* pores = nullptr);
  /// Closes the file, renames it to its final path and writes `<stem>.xdmf`.
  void finish();
  std::int64_t n_frames() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Writes the XDMF companion of a results or packing file by reading what the HDF5 file holds
/// (only datasets that exist are referenced). Atomic.
void write_xdmf_for(const std::string& h5_path, const std::string& xdmf_path);

/// A readable summary of a pore2field HDF5 file: kind, provenance, groups, datasets with
/// shapes and units (for `pore2field info`). InputError if it is not a pore2field file.
std::string describe_file(const std::string& path);

/// Version of the HDF5 library.
std::string hdf5_version();

}  // namespace p2f::io
