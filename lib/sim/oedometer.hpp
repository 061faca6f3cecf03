#pragma once
/// \file Oedometric stages: settling a dry sample to equilibrium under its wall controls, and a
/// consolidation (a load step on the top wall with the fluid drained through it) recorded for
/// comparison with Terzaghi's solution (sim/terzaghi.hpp).

#include "core/error.hpp"
#include "dem/engine.hpp"
#include "sim/coupled_flow.hpp"
#include "sim/terzaghi.hpp"

#include <functional>
#include <vector>

namespace p2f::sim {

/// When a dry sample is at rest.
struct SettleParams {
  Real max_unbalanced_force = 0.01;  ///< [-]
  Real stress_tolerance = 0.01;      ///< Stress-controlled walls within this fraction of their target [-].
  std::int64_t max_steps = 500000;
  std::int64_t check_interval = 200;
};

/// What the stepping loops call at the top of a step, before its coupled update, when the
/// loop's step count has reached a multiple of `interval`: the point where the engine, the
/// coupling and the loop's record hold everything a restart needs (a checkpoint).
struct StepHook {
  std::int64_t interval = 0;  ///< Steps; 0: never.
  std::function<void(std::int64_t steps)> call;
  bool due(std::int64_t steps, std::int64_t resumed_at) const {
    return interval > 0 && call && steps > resumed_at && steps % interval == 0;
  }
};

/// Steps the engine until the unbalanced force and the servo walls satisfy `params`. Returns
/// ok, not_converged (max_steps reached) or the engine's unstable status. `start_step`: the
/// engine step the settling began at (a restarted one), -1: now. The hook fires between
/// check intervals once its interval is crossed.
Status settle(dem::DemEngine& engine, const SettleParams& params, std::int64_t* steps = nullptr,
              const StepHook& hook = {}, std::int64_t start_step = -1);

/// A recorded consolidation.
struct ConsolidationParams {
  Real duration = 0.0;                 ///< [s], > 0
  std::int64_t record_interval = 20;   ///< Steps between records.
  int n_layers = 8;                    ///< Horizontal layers of the pressure profile.
};

struct ConsolidationRecord {
  Real height = 0.0;                   ///< Sample height at the start [m].
  Real start_time = 0.0;               ///< Engine time of the load step [s].
  Real start_top = 0.0;                ///< Top wall position at the load step [m].
  std::int64_t steps = 0;              ///< Coupled steps done.
  std::vector<Real> time;              ///< Since the load step [s].
  std::vector<Real> settlement;        ///< Downward displacement of the top wall [m].
  std::vector<Real> top_stress;        ///< Normal stress on the top wall [Pa].
  std::vector<Real> bottom_stress;     ///< Normal stress on the bottom wall (grains + fluid) [Pa].
  std::vector<Real> layer_height;      ///< Centre of each layer above the bottom at the start [m].
  /// Per record, the mean excess pore pressure of each layer (cells by power centre, weighted
  /// by volume) [Pa].
  std::vector<std::vector<Real>> layer_pressure;
  Real worst_mass_balance = 0.0;       ///< Largest relative imbalance of a solve [-].
  Status status;
};

/// The record so far (for checkpoints; the worst mass balance and the status are set at the end).
template <class Self, class V>
  requires state::Of<Self, ConsolidationRecord>
void describe(Self& r, V& v) {
  using state::Per;
  v.field("height", r.height, "m");
  v.field("start_time", r.start_time, "s");
  v.field("start_top", r.start_top, "m");
  v.field("steps", r.steps, "1");
  v.field("time", r.time, "s", Per::any);
  v.field("settlement", r.settlement, "m", Per::any);
  v.field("top_stress", r.top_stress, "Pa", Per::any);
  v.field("bottom_stress", r.bottom_stress, "Pa", Per::any);
  v.field("layer_height", r.layer_height, "m", Per::any);
  v.field("layer_pressure", r.layer_pressure, "Pa", Per::any);
}

/// Runs the coupled engine for `params.duration` from its current state (the caller has set
/// the load on the top wall and the flow conditions), recording every record_interval steps:
/// start_consolidation() then continue_consolidation().
ConsolidationRecord consolidate(dem::DemEngine& engine, CoupledFlow& flow, const ConsolidationParams& params);
/// An empty record starting at the engine's current state. RunError for a duration <= 0,
/// record_interval < 1 or n_layers < 1.
ConsolidationRecord start_consolidation(const dem::DemEngine& engine, const ConsolidationParams& params);
/// Continues `r` (fresh, or restored from a checkpoint with the engine and the coupling) to
/// its end; `hook` fires at the top of the steps it is due at, except the one `r` resumes at.
void continue_consolidation(dem::DemEngine& engine, CoupledFlow& flow, const ConsolidationParams& params,
                            ConsolidationRecord& r, const StepHook& hook = {});

/// Largest differences of a record from Terzaghi's solution.
struct TerzaghiErrors {
  /// max over records of |settlement - U(t) final_settlement| / final_settlement [-].
  Real settlement = 0.0;
  /// max over records with T >= min_time_factor and layers of |u_layer - u(z, t)| / load [-].
  Real pressure = 0.0;
};

/// Compares `r` with `terzaghi`, `final_settlement` [m] being the settlement U -> 1 stands for
/// (the dry load step's). Pressures before T = min_time_factor are left out: the servo wall is
/// still applying the load.
TerzaghiErrors compare_with_terzaghi(const ConsolidationRecord& r, const Terzaghi& terzaghi, Real final_settlement,
                                     Real min_time_factor = 0.02);

}  // namespace p2f::sim
