// Stage `flow`: coupled DEM-PFV for `duration` with the stage's walls and face pressures or
// flows (permeameter under load, injection through a face) and an optional point source.
#include "core/box_faces.hpp"
#include "core/timer.hpp"
#include "io/csv_file.hpp"
#include "sim/stages/context.hpp"

#include <fmt/format.h>

namespace p2f::sim::stage {

namespace {

std::vector<std::string> columns(bool injecting) {
  std::vector<std::string> cols{"time"};
  for (int w = 0; w < n_walls; ++w) cols.push_back(std::string("inflow_") + std::string(wall_name(w)));
  for (int w = 0; w < n_walls; ++w) cols.push_back(std::string("stress_") + std::string(wall_name(w)));
  for (int w = 0; w < n_walls; ++w) cols.push_back(std::string("position_") + std::string(wall_name(w)));
  if (injecting) {
    cols.push_back("injection_rate");
    cols.push_back("injection_pressure");
  }
  return cols;
}

std::vector<Real> record(const dem::DemEngine& e, const CoupledFlow& flow, Real t0, bool injecting) {
  std::vector<Real> row{e.time() - t0};
  for (Real q : flow.solution().face_inflow) row.push_back(q);
  for (int w = 0; w < n_walls; ++w) row.push_back(e.walls().stress(w));
  for (int w = 0; w < n_walls; ++w) row.push_back(wall_coordinate(w, e.walls().box));
  if (injecting) {
    row.push_back(flow.source_rate());
    row.push_back(flow.solution().cell_pressure[flow.source_cells()[0]]);
  }
  return row;
}

std::string report(const CoupledFlow& flow, const dem::DemEngine& e, const FlowProgress& p, bool injecting,
                   double seconds, const std::string& csv) {
  const pfv::FlowSolution& f = flow.solution();
  const CouplingTimes& t = flow.times();
  std::string text = fmt::format(
      "  {:<24} {} coupled steps in {:.2f} s (volume rates {:.3g}, solve {:.3g}, forces {:.3g}, remesh {:.3g} s), "
      "dt {:.3g} s, {}\n  {:<24} x {:.4g} / {:.4g}, y {:.4g} / {:.4g}, z {:.4g} / {:.4g} m^3/s; worst mass balance {:.2g}\n"
      "  {:<24} {}\n",
      "coupled run", t.steps, seconds, t.volume_rates, t.solve, t.forces, t.remesh, e.time_step(),
      fmt::format("drag rate {:.3g} 1/s, {} solves (every {} steps)", flow.drag_rate(), t.solves, flow.solve_interval()),
      "inflow", f.face_inflow[0], f.face_inflow[1], f.face_inflow[2], f.face_inflow[3], f.face_inflow[4],
      f.face_inflow[5], flow.worst_mass_balance(), "time series", csv);
  if (injecting) {
    const Vec3& x = p.source_position;
    text += fmt::format("  {:<24} {:.4g} m^3/s at ({:.4g}, {:.4g}, {:.4g}) m; pore pressure there {:.4g} Pa\n",
                        "injection", flow.source_rate(), x.x(), x.y(), x.z(), f.cell_pressure[flow.source_cells()[0]]);
  }
  return text;
}

}  // namespace

StageReport flow(Context& c) {
  const StageParams& st = c.stage;
  dem::DemEngine& e = c.engine();
  CoupledFlow flow(c.settings.flow, c.settings.coupling, c.settings.linear_solver);
  flow.set_conditions(st.pressure);
  const bool injecting = st.injection_rate != 0.0;
  const std::size_t n_columns = 1 + 3 * n_walls + (injecting ? 2 : 0);
  // The source sits where it was at the stage's start (a restart keeps that point).
  FlowProgress p;
  if (c.resume) {
    p = c.resumed(c.resume->flow, "flow");
    for (const std::vector<Real>& row : p.rows)
      if (row.size() != n_columns)
        throw InputError(fmt::format("{}: /run/flow/rows ({} columns, the stage has {})", c.resume_file, row.size(),
                                     n_columns));
  } else {
    p.start_time = e.time();
    p.source_position = e.walls().box.lo + st.injection_position.cwiseProduct(e.walls().box.size());
  }
  if (injecting) flow.set_sources({PointSource{p.source_position, st.injection_rate}});
  flow.set_face_flows(st.flux);
  if (c.resume) flow.restore(c.resumed(c.resume->coupling, "coupling"), e);
  const std::int64_t resumed = p.steps;
  Stopwatch clock;
  Status status;
  while (e.time() - p.start_time < st.duration) {
    if (c.checkpoints.interval > 0 && p.steps > resumed && p.steps % c.checkpoints.interval == 0) {
      RunState run = c.checkpoints.begin();
      run.flow = p;
      run.coupling = flow.state();
      c.checkpoints.write(e, run);
    }
    flow.before_step(e);
    if (p.steps % st.record_interval == 0) p.rows.push_back(record(e, flow, p.start_time, injecting));
    if (st.output_interval > 0 && p.steps % st.output_interval == 0) write_coupled_frame(c.out, e, flow);
    status = e.step();
    ++p.steps;
    if (!status.ok()) break;
  }
  flow.final_update(e);
  write_coupled_frame(c.out, e, flow);
  c.sample.packing_changed = true;
  const std::string csv = c.output_path("_" + st.name + ".csv");
  io::write_csv(csv, columns(injecting), p.rows);
  return {st.name, report(flow, e, p, injecting, clock.seconds(), csv), status};
}

}  // namespace p2f::sim::stage
