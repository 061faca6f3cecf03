#pragma once
/// \file Checkpoint files: the complete DEM engine state (dem::EngineState) and the state of
/// the loop around the engine (a described struct of the caller's, e.g. the stage runner's),
/// so that a restarted run continues bit for bit (docs/dem.md "Snapshots and checkpoints").
///
/// HDF5 layout: the structs' own descriptions (io/state_file.hpp): the engine's groups at the
/// root (/spheres, /material, /params, /wall_params, /walls, /pairs, /wall_contacts,
/// /broad_phase, /verlet, /energy, /stepping; describe() in dem/engine_state.hpp and beside
/// each struct), the caller's state under /run, and /metadata (provenance + resolved_config,
/// kind "checkpoint"). Every numeric dataset has its `units`; `pore2field info -v` lists them.
/// Root attributes: format = "pore2field-checkpoint", format_version = 2.

#include "dem/engine_state.hpp"
#include "io/metadata.hpp"
#include "io/state_file.hpp"

#include <functional>
#include <string>

namespace p2f::io {

/// Writes `engine` with the loop's `write_run(root)` and `meta` atomically to `path` (an
/// existing file survives until the new one is complete; `meta.kind` is set to
/// "checkpoint"). InputError naming `path` and the first broken rule when the engine state is
/// inconsistent (dem::EngineState::validate()); RunError when HDF5 fails.
void write_checkpoint_file(const std::string& path, const dem::EngineState& engine, const FileMetadata& meta,
                           const std::function<void(StateWriter& root)>& write_run);

/// Reads a file written by write_checkpoint_file() into `engine` (validated) and `meta`, and
/// calls `read_run(root)` for the loop's state. InputError naming the file and the item when
/// it is not a pore2field checkpoint of this version: missing file, not HDF5, no or another
/// `format` ("x.h5: /@format = pore2field-packing (must be \"pore2field-checkpoint\")"), a
/// missing dataset ("x.h5: '/pairs/shear' (missing dataset)"), a wrong type, shape, units or
/// range, or a state that breaks a rule of dem::EngineState::validate() ("x.h5:
/// pairs.by_second[0] = ...").
void read_checkpoint_file(const std::string& path, dem::EngineState& engine, FileMetadata& meta,
                          const std::function<void(StateReader& root)>& read_run);

/// Everything a checkpoint holds, with the loop's described state `Run` under /run.
template <class Run>
struct Checkpoint {
  dem::EngineState engine;  ///< Pass to dem::DemEngine::restore().
  Run run;
  FileMetadata metadata;    ///< kind "checkpoint".
};

template <class Run>
void write_checkpoint(const std::string& path, const dem::EngineState& engine, const Run& run,
                      const FileMetadata& meta) {
  write_checkpoint_file(path, engine, meta, [&](StateWriter& root) { root.group("run", run); });
}

template <class Run>
Checkpoint<Run> read_checkpoint(const std::string& path) {
  Checkpoint<Run> c;
  read_checkpoint_file(path, c.engine, c.metadata, [&](StateReader& root) { root.group("run", c.run); });
  return c;
}

}  // namespace p2f::io
