// Stage `consolidation`: a load step on the top wall with the stage's drained faces, coupled
// DEM-PFV, recorded and (with `reference`) compared with Terzaghi's solution from the sample's
// own oedometric modulus and permeability.
#include "core/box_faces.hpp"
#include "core/timer.hpp"
#include "io/csv_file.hpp"
#include "pfv/permeability.hpp"
#include "sim/oedometer.hpp"
#include "sim/stages/context.hpp"
#include "sim/terzaghi.hpp"

#include <fmt/format.h>

namespace p2f::sim::stage {

namespace {

/// Settles the sample dry under its current load and, with `reference`, measures the Terzaghi
/// reference: the dry load step (M) on a copy and the permeability along z (K). Returns false
/// with `status` when a settle fails.
bool settle_and_measure(Context& c, dem::DemEngine& e, ConsolidationProgress& p, Status& status) {
  const StageParams& st = c.stage;
  SettleParams settle_params;
  settle_params.max_unbalanced_force = st.max_unbalanced_force;
  settle_params.max_steps = st.max_steps;
  if (Status r = settle(e, settle_params, &p.settle_steps); !r.ok()) return status = r, false;
  p.height = e.walls().box.size().z();
  p.settled_stress = e.walls().stress(z_max);
  if (!st.reference) return true;
  dem::DemEngine dry = e;
  dry.wall_params().faces[z_max].target_stress = p.settled_target + st.load;
  if (Status r = settle(dry, settle_params); !r.ok()) return status = r, false;
  p.dry_settlement = e.walls().box.hi.z() - dry.walls().box.hi.z();
  p.modulus = st.load * p.height / p.dry_settlement;
  pfv::PermeameterParams perm = c.settings.permeameter;
  perm.axes = {2};
  const pfv::PermeabilityReport k =
      pfv::measure_permeability(c.sample.current(), c.settings.flow, perm, c.settings.linear_solver);
  p.K = k.axes[0].K;
  p.K_star = k.axes[0].K_star;
  return true;
}

/// The time series, with Terzaghi's solution beside when the reference was measured.
void write_series(const Context& c, const ConsolidationProgress& p, const Terzaghi& tz, const std::string& csv) {
  const StageParams& st = c.stage;
  const ConsolidationRecord& r = p.record;
  std::vector<std::string> cols{"time", "settlement", "top_stress", "bottom_stress"};
  for (int l = 0; l < st.layers; ++l) cols.push_back(fmt::format("pressure_layer{}", l));
  if (st.reference) {
    cols.push_back("terzaghi_settlement");
    for (int l = 0; l < st.layers; ++l) cols.push_back(fmt::format("terzaghi_layer{}", l));
  }
  std::vector<std::vector<Real>> rows;
  for (std::size_t i = 0; i < r.time.size(); ++i) {
    std::vector<Real> row{r.time[i], r.settlement[i], r.top_stress[i], r.bottom_stress[i]};
    for (Real q : r.layer_pressure[i]) row.push_back(q);
    if (st.reference) {
      row.push_back(tz.degree(r.time[i]) * p.dry_settlement);
      for (Real z : r.layer_height) row.push_back(tz.pressure(z, r.time[i]));
    }
    rows.push_back(std::move(row));
  }
  io::write_csv(csv, cols, rows);
}

/// The stage's lines of the run summary; `resumed_at`: the engine step of the restart.
std::string report(const Context& c, const ConsolidationProgress& p, const Terzaghi& tz, const CoupledFlow& flow,
                   const dem::DemEngine& e, double seconds, std::int64_t resumed_at, const std::string& csv) {
  const StageParams& st = c.stage;
  const ConsolidationRecord& r = p.record;
  std::string text = fmt::format("  {:<24} {} steps to {:.4g} Pa, height {:.5g} m\n", "settled (dry)", p.settle_steps,
                                 p.settled_stress, p.height);
  if (st.reference)
    text += fmt::format("  {:<24} M = {:.4g} Pa (dry step of {:.4g} Pa: settlement {:.4g} m)\n  {:<24} K = {:.4g} m^2, "
                        "K* = {:.4g}\n",
                        "oedometric modulus", p.modulus, st.load, p.dry_settlement, "permeability (z)", p.K, p.K_star);
  if (c.resume) text += fmt::format("  {:<24} from {} at step {}\n", "restarted", c.resume_file, resumed_at);
  const CouplingTimes& t = flow.times();
  text += fmt::format("  {:<24} {} coupled steps in {:.2f} s ({:.3g} ms/step: volume rates {:.3g}, solve {:.3g}, "
                      "forces {:.3g}, remesh {:.3g} s in {} remeshes), dt {:.3g} s, drag rate {:.3g} 1/s, {} solves (every {} "
                      "steps)\n",
                      "coupled run", t.steps, seconds, 1e3 * seconds / std::max<std::int64_t>(1, t.steps),
                      t.volume_rates, t.solve, t.forces, t.remesh, t.remeshes, e.time_step(), flow.drag_rate(), t.solves,
                      flow.solve_interval());
  text += fmt::format("  {:<24} {:.4g} m at t = {:.4g} s; {}\n  {:<24} {:.2g}\n", "settlement", r.settlement.back(),
                      r.time.back(), wall_line(e), "worst mass balance", r.worst_mass_balance);
  if (st.reference) {
    const TerzaghiErrors errors = compare_with_terzaghi(r, tz, p.dry_settlement);
    text += fmt::format("  {:<24} c_v = {:.4g} m^2/s, T_end = {:.3g}; largest error: settlement {:.1f} %, pore "
                        "pressure {:.1f} % of the load (T >= 0.02)\n",
                        "Terzaghi", tz.consolidation_coefficient, tz.time_factor(r.time.back()),
                        100 * errors.settlement, 100 * errors.pressure);
  }
  text += fmt::format("  {:<24} {}\n", "time series", csv);
  return text;
}

}  // namespace

StageReport consolidation(Context& c) {
  const StageParams& st = c.stage;
  const RunSettings& in = c.settings;
  dem::DemEngine& e = c.engine();
  dem::WallControl& top = e.wall_params().faces[z_max];
  if (!c.resume && top.mode != dem::WallMode::stress)
    throw InputError(fmt::format("stages.{}: a consolidation needs walls.z_max.mode = stress (the load is a "
                                 "step of its target stress)", st.name));
  // Before the load step: settled stress and height, and the reference M and K (restored
  // from the checkpoint when resuming).
  ConsolidationProgress p;
  if (c.resume) {
    p = c.resumed(c.resume->consolidation, "consolidation");
  } else {
    p.settled_target = top.target_stress;
    Status failed;
    if (!settle_and_measure(c, e, p, failed)) return {st.name, failed.message + "\n", failed};
  }
  CoupledFlow flow(in.flow, in.coupling, in.linear_solver);
  flow.set_conditions(st.pressure);
  ConsolidationParams cp;
  cp.duration = st.duration;
  cp.record_interval = st.record_interval;
  cp.n_layers = st.layers;
  if (c.resume) {
    flow.restore(c.resumed(c.resume->coupling, "coupling"), e);
  } else {
    top.target_stress = p.settled_target + st.load;
    p.record = start_consolidation(e, cp);
  }
  StepHook hook{c.checkpoints.interval, [&](std::int64_t) {
                  RunState run = c.checkpoints.begin();
                  run.consolidation = p;
                  run.coupling = flow.state();
                  c.checkpoints.write(e, run);
                }};
  const std::int64_t resumed_at = e.step_count();
  Stopwatch clock;
  continue_consolidation(e, flow, cp, p.record, hook);
  const double seconds = clock.seconds();
  write_coupled_frame(c.out, e, flow);
  c.sample.packing_changed = true;
  const Terzaghi tz{p.height, st.load, st.reference ? p.K * p.modulus / in.flow.viscosity : 0.0};
  const std::string csv = c.output_path("_" + st.name + ".csv");
  write_series(c, p, tz, csv);
  return {st.name, report(c, p, tz, flow, e, seconds, resumed_at, csv), p.record.status};
}

}  // namespace p2f::sim::stage
