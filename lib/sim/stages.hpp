#pragma once
/// \file Scenario stages (YAML section `stages`, an ordered mapping from stage name to its
/// settings; docs/config.md) and the runner that executes them in order on one sample.
///
/// Kinds:
///   pack          loose cloud + growth and lubrication (sections psd, cloud, pack)
///   load          read a packing file (`packing`)
///   settle        dry DEM under the stage's wall controls until equilibrium
///   permeameter   steady permeability of the current sample (section permeameter)
///   consolidation a load step `load` on the top wall with the stage's drained faces, coupled
///                 DEM-PFV for `duration`; with `reference: true` also the dry load step (the
///                 sample's own oedometric modulus M) and a permeameter along z (K), compared
///                 with Terzaghi's solution (c_v = K M / mu)
///   flow          coupled DEM-PFV for `duration` with the stage's walls and face pressures
///                 (permeameter under load, injection through a face) and an optional point
///                 source (injection at a point)
/// Model no more than the scene needs: dry stages carry no fluid, the mesh exists only in
/// coupled stages and is rebuilt only when something moved.

#include "core/error.hpp"
#include "core/progress.hpp"
#include "dem/engine.hpp"
#include "io/metadata.hpp"
#include "io/results_file.hpp"
#include "particles/packing.hpp"
#include "pfv/permeability.hpp"
#include "sim/run_settings.hpp"
#include "sim/run_state.hpp"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace p2f::sim {

/// What a stage reports (one block of the run's summary).
struct StageReport {
  StageReport() = default;
  StageReport(std::string stage, std::string lines, Status outcome)
      : name(std::move(stage)), text(std::move(lines)), status(std::move(outcome)) {}

  std::string name;
  std::string text;   ///< Lines for the terminal.
  Status status;
  /// permeameter: the measurement (for the perm command's JSON and pore fields).
  std::optional<pfv::PermeabilityReport> permeability;
  /// pack: the packing file written (`<...>_failed.h5` when the packing diverged).
  std::string packing_file;
};

/// The sample as it goes from stage to stage.
struct Sample {
  particles::Packing packing;
  std::optional<dem::DemEngine> engine;  ///< From the first DEM stage on.
  bool packing_changed = false;          ///< The packing file is to be written at the end.
  /// The packing in the engine's current state.
  particles::Packing current() const;
};

/// Where a stage writes when it runs outside a run (run_stage()).
struct StageOutputs {
  io::ResultsWriter* results = nullptr;  ///< Frames; null: none.
  std::string packing_file;              ///< pack: the packing file; empty: `<name>_packing.h5`.
};

/// Runs one stage of `settings` on `sample` outside a run, as the run would (the pack and
/// perm commands): frames only into `outputs.results`, no checkpoints. RunError for a stage
/// that steps the engine (those need a run: run_stages()).
StageReport run_stage(const RunSettings& settings, const StageParams& stage, Sample& sample,
                      const io::FileMetadata& metadata, ProgressStyle progress, const StageOutputs& outputs = {});

/// Where a restarted run continues: a checkpoint that run_stages() wrote, and its path.
struct RestartPoint {
  std::string path;
  RunCheckpoint data;  ///< read_run_checkpoint(path)
};

/// Runs every stage in order, writing `<dir>/<name>.h5` (+ .xdmf) with a frame per stage end
/// (and per output_interval in coupled stages), `<name>_packing.h5` after the last stage that
/// changed the packing, and `<name>_<stage>.csv` time series for coupled stages. Stops at the
/// first stage that fails (the results written so far are kept) and returns the reports.
/// `metadata` (provenance, resolved configuration) goes into every file written.
///
/// Stages that step the engine (settle, consolidation, flow) write `<name>_checkpoint.h5`
/// every output.checkpoint_interval steps. With `restart`, the run starts at the checkpoint's
/// stage, from its engine, coupling and records, and continues bit for bit as the run that
/// wrote it (same thread count); the earlier stages are not repeated. InputError when the
/// checkpoint's stage is not the settings' stage of that number.
std::vector<StageReport> run_stages(const RunSettings& settings, const io::FileMetadata& metadata,
                                    ProgressStyle progress, const RestartPoint* restart = nullptr);

}  // namespace p2f::sim
