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
#include "dem/dem_params.hpp"
#include "dem/walls.hpp"
#include "io/metadata.hpp"
#include "io/output_params.hpp"
#include "linalg/spd_solver.hpp"
#include "packing/packer.hpp"
#include "particles/loose_cloud.hpp"
#include "particles/material.hpp"
#include "particles/psd.hpp"
#include "pfv/flow_params.hpp"
#include "pfv/permeability.hpp"
#include "sim/coupled_flow.hpp"
#include "sim/run_state.hpp"

#include <array>
#include <string>
#include <vector>

namespace p2f::sim {

enum class StageKind { pack, load, settle, permeameter, consolidation, flow };

/// One stage (YAML `stages.<name>`).
struct StageParams {
  std::string name;
  StageKind kind = StageKind::settle;
  /// load: packing file (HDF5 or `x y z r` text).
  std::string packing;
  /// settle, consolidation, flow: wall controls (YAML `walls.<face>`; default fixed).
  dem::WallParams walls;
  /// consolidation, flow: faces with an imposed pressure (YAML `pressure.<face>`); others no flux.
  pfv::BoundaryConditions pressure{};
  /// flow: imposed flows into the sample through faces (YAML `flux.<face>`) [m^3/s]; 0: none.
  std::array<Real, n_walls> flux{};
  /// flow: a point source (YAML `injection: {position, rate}`): position as fractions of the
  /// box at the stage's start (0..1 per axis; [0.5, 0.5, 0.5] is the centre) and volume rate
  /// [m^3/s]; rate 0: none.
  Vec3 injection_position = Vec3::Constant(0.5);
  Real injection_rate = 0.0;
  /// consolidation, flow: simulated time [s], > 0.
  Real duration = 0.0;
  /// consolidation: stress step on the top wall (z_max) over its settled stress [Pa], > 0.
  Real load = 0.0;
  /// consolidation: also run the dry load step and the permeameter for the Terzaghi reference.
  bool reference = true;
  /// consolidation: layers of the recorded pressure profile [-].
  int layers = 8;
  /// consolidation, flow: steps between records of the time series [-].
  std::int64_t record_interval = 50;
  /// consolidation, flow: steps between result frames (spheres and pores) [-]; 0: end only.
  std::int64_t output_interval = 0;
  /// settle: equilibrium criteria.
  Real max_unbalanced_force = 0.01;
  std::int64_t max_steps = 500000;
};

/// Everything a run is set up with (config::Scenario is this plus where it came from).
struct RunSettings {
  particles::PsdParams psd;
  particles::LooseCloudParams cloud;
  particles::Material material;
  dem::DemParams dem;
  packing::PackParams pack;
  pfv::FlowParams flow;
  pfv::PermeameterParams permeameter;
  CouplingParams coupling;
  linalg::SolverParams linear_solver;
  io::OutputParams output;
  std::vector<StageParams> stages;  ///< Empty: one `pack` stage.
};

/// What a stage reports (one block of the run's summary).
struct StageReport {
  std::string name;
  std::string text;   ///< Lines for the terminal.
  Status status;
};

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
