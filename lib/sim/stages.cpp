#include "sim/stages.hpp"

#include "core/box_faces.hpp"
#include "core/progress.hpp"
#include "core/timer.hpp"
#include "dem/engine.hpp"
#include "dem/measures.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint_file.hpp"
#include "io/packing_file.hpp"
#include "io/results_file.hpp"
#include "sim/checkpoint_state.hpp"
#include "sim/oedometer.hpp"
#include "sim/pore_frame.hpp"
#include "sim/terzaghi.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <optional>
#include <sstream>

namespace p2f::sim {

namespace {

std::string output_path(const io::OutputParams& out, const std::string& suffix) {
  return (std::filesystem::path(out.directory) / (out.name + suffix)).string();
}

/// Writes the checkpoints of one stage: the engine plus the stage's position in the run and
/// whatever the stage adds.
struct Checkpointer {
  std::string path;
  std::int64_t interval = 0;
  const io::FileMetadata* metadata = nullptr;
  std::size_t stage_index = 0;
  std::string stage_name;

  io::CheckpointExtras extras() const {
    io::CheckpointExtras x;
    x.integers["stage_index"] = {static_cast<std::int64_t>(stage_index)};
    x.strings["stage"] = stage_name;
    return x;
  }
  void write(const dem::DemEngine& e, const io::CheckpointExtras& x) const {
    Stopwatch clock;
    io::write_checkpoint(path, e.snapshot(), x, *metadata);
    spdlog::info("checkpoint at step {} (t = {:.6g} s): {} ({:.2f} s)", e.step_count(), e.time(), path, clock.seconds());
  }
};

/// The sample as it goes from stage to stage.
struct State {
  particles::Packing packing;
  std::optional<dem::DemEngine> engine;  // from the first DEM stage on
  bool packing_changed = false;
  /// The packing in the engine's current state.
  particles::Packing current() const {
    if (!engine) return packing;
    particles::Packing p = packing;
    p.box = engine->walls().box;
    p.spheres = engine->particles();
    return p;
  }
};

dem::DemEngine& engine_for(State& s, const RunSettings& in, const StageParams& st) {
  if (!s.engine) s.engine.emplace(s.packing.spheres, s.packing.box, in.material, in.dem, st.walls);
  else s.engine->wall_params() = st.walls;
  return *s.engine;
}

std::vector<io::Field> particle_fields(const particles::ParticleSet& sp) {
  std::vector<io::Field> f;
  f.push_back({"fluid_force", "N", {}, sp.external_force});
  return f;
}

void write_coupled_frame(io::ResultsWriter& out, const dem::DemEngine& e, const CoupledFlow& flow) {
  io::PoreFrame pores = pore_mesh_frame(flow.mesh(), e.particles());
  pores.cell_fields.push_back({"pressure", "Pa", flow.solution().cell_pressure, {}});
  pores.cell_fields.push_back({"void_volume", "m^3", flow.geometry().void_volume, {}});
  out.write_frame(e.time(), e.step_count(), e.particles(), particle_fields(e.particles()), &pores);
}

std::string wall_line(const dem::DemEngine& e) {
  const dem::WallState& w = e.walls();
  return fmt::format("wall stresses x {:.4g} / {:.4g}, y {:.4g} / {:.4g}, z {:.4g} / {:.4g} Pa", w.stress(x_min),
                     w.stress(x_max), w.stress(y_min), w.stress(y_max), w.stress(z_min), w.stress(z_max));
}

/// A time series as CSV, written atomically.
void write_csv(const std::string& path, const std::vector<std::string>& columns,
               const std::vector<std::vector<Real>>& rows) {
  std::ostringstream s;
  for (std::size_t c = 0; c < columns.size(); ++c) s << (c ? "," : "") << columns[c];
  s << "\n";
  for (const auto& r : rows) {
    for (std::size_t c = 0; c < r.size(); ++c) s << (c ? "," : "") << fmt::format("{:.10g}", r[c]);
    s << "\n";
  }
  io::write_text_file_atomically(path, s.str());
}

StageReport run_consolidation(State& s, const RunSettings& in, const StageParams& st, io::ResultsWriter& out,
                              const Checkpointer& ckpt, const ExtrasReader* resume) {
  StageReport rep{st.name, {}, {}};
  dem::DemEngine& e = resume ? *s.engine : engine_for(s, in, st);
  dem::WallControl& top = e.wall_params().faces[z_max];
  if (!resume && top.mode != dem::WallMode::stress)
    throw InputError(fmt::format("stages.{}: a consolidation needs walls.z_max.mode = stress (the load is a "
                                 "step of its target stress)", st.name));
  // Before the load step: settled stress and height, and the reference M and K (restored
  // from the checkpoint when resuming).
  Real s0 = top.target_stress, settled_stress = 0, height = 0, modulus = 0, K = 0, K_star = 0, dry_settlement = 0;
  std::int64_t settle_steps = 0;
  if (resume) {
    const std::vector<double>& c = resume->reals("consolidation.reference", 7);
    s0 = c[0], settled_stress = c[1], height = c[2], modulus = c[3], K = c[4], K_star = c[5], dry_settlement = c[6];
    settle_steps = resume->integer("consolidation.settle_steps");
  } else {
    SettleParams settle_params;
    settle_params.max_unbalanced_force = st.max_unbalanced_force;
    settle_params.max_steps = st.max_steps;
    if (Status r = settle(e, settle_params, &settle_steps); !r.ok()) return {st.name, r.message + "\n", r};
    height = e.walls().box.size().z();
    settled_stress = e.walls().stress(z_max);
    if (st.reference) {
      dem::DemEngine dry = e;
      dry.wall_params().faces[z_max].target_stress = s0 + st.load;
      if (Status r = settle(dry, settle_params); !r.ok()) return {st.name, r.message + "\n", r};
      dry_settlement = e.walls().box.hi.z() - dry.walls().box.hi.z();
      modulus = st.load * height / dry_settlement;
      pfv::PermeameterParams perm = in.permeameter;
      perm.axes = {2};
      const pfv::PermeabilityReport k = pfv::measure_permeability(s.current(), in.flow, perm, in.linear_solver);
      K = k.axes[0].K;
      K_star = k.axes[0].K_star;
    }
  }
  std::string text = fmt::format("  {:<24} {} steps to {:.4g} Pa, height {:.5g} m\n", "settled (dry)", settle_steps,
                                 settled_stress, height);
  if (st.reference)
    text += fmt::format("  {:<24} M = {:.4g} Pa (dry step of {:.4g} Pa: settlement {:.4g} m)\n  {:<24} K = {:.4g} m^2, "
                        "K* = {:.4g}\n",
                        "oedometric modulus", modulus, st.load, dry_settlement, "permeability (z)", K, K_star);
  if (resume) text += fmt::format("  {:<24} from {} at step {}\n", "restarted", resume->file(), e.step_count());
  CoupledFlow flow(in.flow, in.coupling, in.linear_solver);
  flow.set_conditions(st.pressure);
  ConsolidationParams cp;
  cp.duration = st.duration;
  cp.record_interval = st.record_interval;
  cp.n_layers = st.layers;
  ConsolidationRecord r;
  if (resume) {
    r = get_consolidation_record(*resume);
    flow.restore(get_coupled_flow_state(*resume), e);
  } else {
    top.target_stress = s0 + st.load;
    r = start_consolidation(e, cp);
  }
  StepHook hook{ckpt.interval, [&](std::int64_t) {
                  io::CheckpointExtras x = ckpt.extras();
                  x.reals["consolidation.reference"] = {s0, settled_stress, height, modulus, K, K_star, dry_settlement};
                  x.integers["consolidation.settle_steps"] = {settle_steps};
                  put_consolidation_record(r, x);
                  put_coupled_flow_state(flow.state(), x);
                  ckpt.write(e, x);
                }};
  Stopwatch clock;
  continue_consolidation(e, flow, cp, r, hook);
  const double seconds = clock.seconds();
  write_coupled_frame(out, e, flow);
  s.packing_changed = true;
  // Time series, with Terzaghi's solution beside when the reference was measured.
  std::vector<std::string> cols{"time", "settlement", "top_stress", "bottom_stress"};
  for (int l = 0; l < st.layers; ++l) cols.push_back(fmt::format("pressure_layer{}", l));
  const Terzaghi tz{height, st.load, st.reference ? K * modulus / in.flow.viscosity : 0.0};
  if (st.reference) {
    cols.push_back("terzaghi_settlement");
    for (int l = 0; l < st.layers; ++l) cols.push_back(fmt::format("terzaghi_layer{}", l));
  }
  std::vector<std::vector<Real>> rows;
  for (std::size_t i = 0; i < r.time.size(); ++i) {
    std::vector<Real> row{r.time[i], r.settlement[i], r.top_stress[i], r.bottom_stress[i]};
    for (Real p : r.layer_pressure[i]) row.push_back(p);
    if (st.reference) {
      row.push_back(tz.degree(r.time[i]) * dry_settlement);
      for (Real z : r.layer_height) row.push_back(tz.pressure(z, r.time[i]));
    }
    rows.push_back(std::move(row));
  }
  const TerzaghiErrors errors = st.reference ? compare_with_terzaghi(r, tz, dry_settlement) : TerzaghiErrors{};
  const std::string csv = output_path(in.output, "_" + st.name + ".csv");
  write_csv(csv, cols, rows);
  const CouplingTimes& t = flow.times();
  text += fmt::format("  {:<24} {} coupled steps in {:.2f} s ({:.3g} ms/step: volume rates {:.3g}, solve {:.3g}, "
                      "forces {:.3g}, remesh {:.3g} s in {} remeshes), dt {:.3g} s, drag rate {:.3g} 1/s, {} solves (every {} "
                      "steps)\n",
                      "coupled run", t.steps, seconds, 1e3 * seconds / std::max<std::int64_t>(1, t.steps),
                      t.volume_rates, t.solve, t.forces, t.remesh, t.remeshes, e.time_step(), flow.drag_rate(), t.solves,
                      flow.solve_interval());
  text += fmt::format("  {:<24} {:.4g} m at t = {:.4g} s; {}\n  {:<24} {:.2g}\n", "settlement", r.settlement.back(),
                      r.time.back(), wall_line(e), "worst mass balance", r.worst_mass_balance);
  if (st.reference)
    text += fmt::format("  {:<24} c_v = {:.4g} m^2/s, T_end = {:.3g}; largest error: settlement {:.1f} %, pore "
                        "pressure {:.1f} % of the load (T >= 0.02)\n",
                        "Terzaghi", tz.consolidation_coefficient, tz.time_factor(r.time.back()),
                        100 * errors.settlement, 100 * errors.pressure);
  text += fmt::format("  {:<24} {}\n", "time series", csv);
  rep.text = text;
  rep.status = r.status;
  return rep;
}

StageReport run_flow(State& s, const RunSettings& in, const StageParams& st, io::ResultsWriter& out,
                     const Checkpointer& ckpt, const ExtrasReader* resume) {
  dem::DemEngine& e = resume ? *s.engine : engine_for(s, in, st);
  CoupledFlow flow(in.flow, in.coupling, in.linear_solver);
  flow.set_conditions(st.pressure);
  const bool injecting = st.injection_rate != 0.0;
  // The source sits where it was at the stage's start (a restart keeps that point).
  Vec3 source = e.walls().box.lo + st.injection_position.cwiseProduct(e.walls().box.size());
  if (resume && injecting) {
    const std::vector<double>& q = resume->reals("flow.source_position", 3);
    source = Vec3(q[0], q[1], q[2]);
  }
  if (injecting) flow.set_sources({PointSource{source, st.injection_rate}});
  flow.set_face_flows(st.flux);
  const std::size_t n_columns = 1 + 3 * n_walls + (injecting ? 2 : 0);
  std::vector<std::vector<Real>> rows;
  Real t0 = e.time();
  std::int64_t n = 0;
  if (resume) {
    t0 = resume->real("flow.start_time");
    n = resume->integer("flow.steps");
    const std::vector<double>& flat = resume->reals("flow.rows");
    if (flat.size() % n_columns != 0)
      throw InputError(fmt::format("{}: /extras/reals/flow.rows ({} values: not rows of {})", resume->file(),
                                   flat.size(), n_columns));
    for (std::size_t i = 0; i < flat.size(); i += n_columns)
      rows.emplace_back(flat.begin() + static_cast<std::ptrdiff_t>(i),
                        flat.begin() + static_cast<std::ptrdiff_t>(i + n_columns));
    flow.restore(get_coupled_flow_state(*resume), e);
  }
  const std::int64_t resumed = n;
  auto checkpoint = [&] {
    io::CheckpointExtras x = ckpt.extras();
    x.reals["flow.start_time"] = {t0};
    x.integers["flow.steps"] = {n};
    if (injecting) x.reals["flow.source_position"] = {source.x(), source.y(), source.z()};
    std::vector<double> flat;
    for (const auto& row : rows) flat.insert(flat.end(), row.begin(), row.end());
    x.reals["flow.rows"] = std::move(flat);
    put_coupled_flow_state(flow.state(), x);
    ckpt.write(e, x);
  };
  Stopwatch clock;
  Status status;
  while (e.time() - t0 < st.duration) {
    if (ckpt.interval > 0 && n > resumed && n % ckpt.interval == 0) checkpoint();
    flow.before_step(e);
    if (n % st.record_interval == 0) {
      std::vector<Real> row{e.time() - t0};
      for (Real q : flow.solution().face_inflow) row.push_back(q);
      for (int w = 0; w < n_walls; ++w) row.push_back(e.walls().stress(w));
      for (int w = 0; w < n_walls; ++w) row.push_back(wall_coordinate(w, e.walls().box));
      if (injecting) {
        row.push_back(flow.source_rate());
        row.push_back(flow.solution().cell_pressure[flow.source_cells()[0]]);
      }
      rows.push_back(std::move(row));
    }
    if (st.output_interval > 0 && n % st.output_interval == 0) write_coupled_frame(out, e, flow);
    status = e.step();
    ++n;
    if (!status.ok()) break;
  }
  flow.final_update(e);
  write_coupled_frame(out, e, flow);
  s.packing_changed = true;
  std::vector<std::string> cols{"time"};
  for (int w = 0; w < n_walls; ++w) cols.push_back(std::string("inflow_") + std::string(wall_name(w)));
  for (int w = 0; w < n_walls; ++w) cols.push_back(std::string("stress_") + std::string(wall_name(w)));
  for (int w = 0; w < n_walls; ++w) cols.push_back(std::string("position_") + std::string(wall_name(w)));
  if (injecting) {
    cols.push_back("injection_rate");
    cols.push_back("injection_pressure");
  }
  const std::string csv = output_path(in.output, "_" + st.name + ".csv");
  write_csv(csv, cols, rows);
  const pfv::FlowSolution& f = flow.solution();
  const CouplingTimes& t = flow.times();
  std::string text = fmt::format(
      "  {:<24} {} coupled steps in {:.2f} s (volume rates {:.3g}, solve {:.3g}, forces {:.3g}, remesh {:.3g} s), "
      "dt {:.3g} s, {}\n  {:<24} x {:.4g} / {:.4g}, y {:.4g} / {:.4g}, z {:.4g} / {:.4g} m^3/s; worst mass balance {:.2g}\n"
      "  {:<24} {}\n",
      "coupled run", t.steps, clock.seconds(), t.volume_rates, t.solve, t.forces, t.remesh, e.time_step(),
      fmt::format("drag rate {:.3g} 1/s, {} solves (every {} steps)", flow.drag_rate(), t.solves, flow.solve_interval()),
      "inflow",
      f.face_inflow[0], f.face_inflow[1], f.face_inflow[2], f.face_inflow[3], f.face_inflow[4], f.face_inflow[5],
      flow.worst_mass_balance(), "time series", csv);
  if (injecting)
    text += fmt::format("  {:<24} {:.4g} m^3/s at ({:.4g}, {:.4g}, {:.4g}) m; pore pressure there {:.4g} Pa\n", "injection",
                        flow.source_rate(), source.x(), source.y(), source.z(),
                        f.cell_pressure[flow.source_cells()[0]]);
  return {st.name, text, status};
}

}  // namespace

std::vector<StageReport> run_stages(const RunSettings& in, const io::FileMetadata& metadata, ProgressStyle style,
                                    const RestartPoint* restart) {
  std::vector<StageParams> stages = in.stages;
  if (stages.empty()) {
    StageParams p;
    p.name = "pack";
    p.kind = StageKind::pack;
    stages.push_back(p);
  }
  State s;
  std::size_t first = 0;
  std::optional<ExtrasReader> restored;
  if (restart) {
    restored.emplace(restart->data.extras, restart->path);
    const std::int64_t index = restored->integer("stage_index");
    const std::string& name = restored->string("stage");
    if (index < 0 || static_cast<std::size_t>(index) >= stages.size() ||
        stages[static_cast<std::size_t>(index)].name != name)
      throw InputError(fmt::format("{}: a checkpoint of stage {} '{}', but the scenario's stage {} is {} (restart "
                                   "with the scenario the checkpoint was written by)",
                                   restart->path, index + 1, name, index + 1,
                                   index >= 0 && static_cast<std::size_t>(index) < stages.size()
                                       ? "'" + stages[static_cast<std::size_t>(index)].name + "'"
                                       : std::string("missing")));
    first = static_cast<std::size_t>(index);
    const StageKind kind = stages[first].kind;
    if (kind != StageKind::settle && kind != StageKind::consolidation && kind != StageKind::flow)
      throw InputError(fmt::format("{}: stage '{}' does not step the engine and cannot be restarted", restart->path, name));
    s.engine.emplace(dem::DemEngine::restore(restart->data.snapshot));
    s.packing.box = s.engine->walls().box;
    s.packing.spheres = s.engine->particles();
  }
  io::ResultsWriter out(output_path(in.output, ".h5"), metadata);
  std::vector<StageReport> reports;
  for (std::size_t i = first; i < stages.size(); ++i) {
    const StageParams& st = stages[i];
    const ExtrasReader* resume = restart && i == first ? &*restored : nullptr;
    spdlog::info("stage {}/{}: {}{}", i + 1, stages.size(), st.name, resume ? " (restarted)" : "");
    Stopwatch clock;
    StageReport rep{st.name, {}, {}};
    Checkpointer ckpt{output_path(in.output, "_checkpoint.h5"), in.output.checkpoint_interval, &metadata, i, st.name};
    switch (st.kind) {
      case StageKind::pack: {
        particles::Packing cloud;
        {
          Progress progress("loose cloud", in.cloud.n, "spheres", style);
          cloud = particles::make_loose_cloud(in.psd, in.cloud, &progress);
        }
        out.write_frame(0.0, 0, cloud.spheres);
        packing::PackResult packed;
        {
          Progress progress("packing (porosity)", 1000, "per mille", style);
          packed = packing::pack(cloud, in.material, in.dem, in.pack, &progress);
        }
        s.packing = packed.packing;
        s.engine.reset();
        out.write_frame(packed.final_measures.time, packed.steps, s.packing.spheres);
        io::write_packing(output_path(in.output, "_packing.h5"), s.packing, metadata, packed.history);
        if (in.output.write_text) io::write_packing_text(output_path(in.output, "_packing.txt"), s.packing);
        rep.text = fmt::format("  {:<24} {} spheres, porosity {:.4f} (target {:.4f}), {} steps, {:.1f} s\n",
                               "packed", s.packing.spheres.n(), particles::porosity(s.packing), in.pack.target_porosity,
                               packed.steps, packed.wall_seconds);
        rep.status = packed.status;
        s.packing_changed = false;  // just written with its history
        break;
      }
      case StageKind::load: {
        s.packing = io::read_packing_any(st.packing);
        s.engine.reset();
        out.write_frame(0.0, 0, s.packing.spheres);
        rep.text = fmt::format("  {:<24} {} spheres from {}, porosity {:.4f}\n", "loaded", s.packing.spheres.n(),
                               st.packing, particles::porosity(s.packing));
        break;
      }
      case StageKind::settle: {
        dem::DemEngine& e = resume ? *s.engine : engine_for(s, in, st);
        SettleParams p;
        p.max_unbalanced_force = st.max_unbalanced_force;
        p.max_steps = st.max_steps;
        const std::int64_t start = resume ? resume->integer("settle.start_step") : e.step_count();
        StepHook hook{ckpt.interval, [&](std::int64_t) {
                        io::CheckpointExtras x = ckpt.extras();
                        x.integers["settle.start_step"] = {start};
                        ckpt.write(e, x);
                      }};
        std::int64_t steps = 0;
        rep.status = settle(e, p, &steps, hook, start);
        out.write_frame(e.time(), e.step_count(), e.particles());
        s.packing_changed = true;
        const dem::DemMeasures m = dem::measure(e);
        rep.text = fmt::format("  {:<24} {} steps, unbalanced force {:.3g}, porosity {:.4f}; {}\n", "settled", steps,
                               m.unbalanced_force, m.porosity, wall_line(e));
        if (resume) rep.text += fmt::format("  {:<24} from {}\n", "restarted", resume->file());
        break;
      }
      case StageKind::permeameter: {
        const pfv::PermeabilityReport r = pfv::measure_permeability(s.current(), in.flow, in.permeameter, in.linear_solver);
        static constexpr const char* axis_name[3] = {"x", "y", "z"};
        rep.text = fmt::format("  {:<24} porosity {:.4f}, D* {:.4g} m, {} cells, {} pores\n", "sample",
                               r.measures.porosity, r.measures.d_star, r.n_cells, r.n_pores);
        for (const pfv::AxisPermeability& a : r.axes)
          rep.text += fmt::format("  {:<24} K = {:.4g} m^2, K* = {:.4g}, k = {:.4g} m/s, mass balance {:.2g}\n",
                                  fmt::format("permeability ({})", axis_name[a.axis]), a.K, a.K_star,
                                  a.hydraulic_conductivity, a.mass_balance);
        for (const pfv::Estimate& est : r.estimates)
          rep.text += fmt::format("  {:<24} K = {:.4g} m^2, K* = {:.4g}\n", est.name, est.K, est.K_star);
        break;
      }
      case StageKind::consolidation: rep = run_consolidation(s, in, st, out, ckpt, resume); break;
      case StageKind::flow: rep = run_flow(s, in, st, out, ckpt, resume); break;
    }
    rep.text += fmt::format("  {:<24} {:.2f} s\n", "stage time", clock.seconds());
    reports.push_back(rep);
    if (!rep.status.ok()) break;
  }
  if (s.packing_changed && s.engine) {  // the final state, in both forms
    io::write_packing(output_path(in.output, "_packing.h5"), s.current(), metadata, {});
    if (in.output.write_text) io::write_packing_text(output_path(in.output, "_packing.txt"), s.current());
  }
  out.finish();
  return reports;
}

}  // namespace p2f::sim
