#include "cmd_perm_lbm.hpp"
#include "perm_report.hpp"

#include "core/error.hpp"
#include "core/timer.hpp"
#include "io/lattice_file.hpp"
#include "io/packing_file.hpp"
#include "lbm/permeability.hpp"

#include <fmt/format.h>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

namespace p2f::app {

namespace {

std::string text_report(const PermOptions& o, const lbm::LbmPermeabilityReport& r, double read_s) {
  const auto& m = r.measures;
  std::string out = fmt::format("pore2field perm {} (lattice Boltzmann)\n", o.packing);
  auto row = [&out](const std::string& k, const std::string& v) { out += fmt::format("  {:<26} {}\n", k, v); };
  row("spheres", fmt::format("{}", m.n_spheres));
  row("lattice", fmt::format("{} x {} x {} nodes, h = {:.6g} m ({:.4g} per smallest diameter; edges within {:.1e} "
                             "of the box)", r.grid.n[0], r.grid.n[1], r.grid.n[2], r.grid.h,
                             r.resolution, r.box_mismatch));
  row("walls", o.walls);
  row("porosity", fmt::format("{:.6f} (lattice {:.6f})", m.porosity, r.lattice_porosity));
  row("D* = V_void / S_wetted", fmt::format("{:.6g} m", m.d_star));
  for (const auto& a : r.axes) {
    out += pfv::axis_text(a.axis, a.K, a.K_star, a.hydraulic_conductivity, a.inflow, a.outflow);
    row("flux balance", fmt::format("{:.2e}", a.solve.flux_balance));
    if (a.dead_nodes > 0) row("closed pockets", fmt::format("{} fluid nodes (no flux; solid for this axis)", a.dead_nodes));
    row("iterations", fmt::format("{} ({}; last relative change {:.2e}, checked every {})", a.solve.iterations,
                                  a.solve.converged ? "converged" : "NOT converged", a.solve.relative_change,
                                  a.solve.check_interval));
    row("lattice speed", fmt::format("{:.1f} M node updates/s on {} process{}", a.solve.mlups, a.solve.ranks,
                                     a.solve.ranks > 1 ? "es" : ""));
  }
  out += estimates_text("LBM", r.estimates, r.axes.front().K);
  row("times", times_text(read_s, r.times));
  row("peak memory", fmt::format("{:.1f} MB (this process)", static_cast<double>(peak_memory_bytes()) / 1e6));
  return out;
}

nlohmann::json json_report(const PermOptions& o, const lbm::LbmPermeabilityReport& r, double read_s) {
  const auto& m = r.measures;
  nlohmann::json j;
  j["file"] = o.packing;
  j["model"] = "lbm";
  j["n_spheres"] = m.n_spheres;
  j["lattice"] = {{"nodes", r.grid.n}, {"spacing", r.grid.h}, {"resolution", r.resolution}, {"requested_resolution", o.resolution},
                  {"box_mismatch", r.box_mismatch},
                  {"porosity", r.lattice_porosity}, {"tau", o.lbm_tau}};
  j["walls"] = o.walls;
  put_packing_measures(j, m);
  for (const auto& a : r.axes) {
    nlohmann::json x =
        axis_json(a.axis, a.K, a.K_star, a.hydraulic_conductivity, a.inflow, a.outflow, a.solve.flux_balance);
    x["closed_pocket_nodes"] = a.dead_nodes;
    x["iterations"] = a.solve.iterations;
    x["converged"] = a.solve.converged;
    x["relative_change"] = a.solve.relative_change;
    x["check_interval"] = a.solve.check_interval;
    x["ranks"] = a.solve.ranks;
    x["mlups"] = a.solve.mlups;
    x["seconds"] = a.solve.seconds;
    j["axes"].push_back(x);
  }
  put_estimates_and_times(j, r.estimates, read_s, r.times);
  return j;
}

void write_fields(const std::string& path, const PermOptions& o, const lbm::LbmPermeabilityReport& r,
                  const std::string& resolved_yaml) {
  io::LatticeFields f;
  f.n = r.grid.n;
  f.h = r.grid.h;
  f.origin = r.grid.origin;
  f.solid.assign(r.grid.solid.begin(), r.grid.solid.end());
  for (const auto& a : r.axes) {
    f.fields.push_back({fmt::format("velocity_{}", axis_name[a.axis]), "m/s", 3, a.velocity});
    f.fields.push_back({fmt::format("pressure_{}", axis_name[a.axis]), "Pa", 1, a.pressure});
  }
  f.configuration = resolved_yaml;
  f.lattice_options = nlohmann::json{{"model", "lbm"},
                                     {"walls", o.walls},
                                     {"resolution", o.resolution},
                                     {"tolerance", o.lbm_tolerance},
                                     {"tau", o.lbm_tau}}
                          .dump();
  io::write_lattice_fields(path, f);
}

}  // namespace

int perm_lbm(const PermOptions& o, const pfv::FlowParams& flow, const pfv::PermeameterParams& permeameter,
             const std::string& resolved_yaml, const Context& ctx) {
  lbm::start_parallel_runtime();
  const bool main_rank = lbm::world_rank() == 0;
  if (!main_rank) spdlog::set_level(spdlog::level::warn);
  if (!(o.lbm_tolerance > 0 && o.lbm_tolerance < 1))
    throw input_error({}, "--lbm-tolerance", fmt::format("{}", o.lbm_tolerance), "must be in (0, 1)");
  if (!(o.lbm_tau > 0.5)) throw input_error({}, "--lbm-tau", fmt::format("{}", o.lbm_tau), "must exceed 1/2");
  lbm::LbmOptions opt;
  opt.resolution = o.resolution;
  opt.walls = o.walls == "no-slip" ? lbm::Walls::no_slip : lbm::Walls::slip;
  opt.tau = o.lbm_tau;
  opt.tolerance = o.lbm_tolerance;
  opt.keep_fields = !o.output.empty();
  Stopwatch clock;
  const particles::Packing packing = io::read_packing_any(o.packing);
  const double read_s = clock.seconds();
  Progress progress("perm lbm", 1 + static_cast<std::int64_t>(permeameter.axes.size()), "phases",
                    (o.json || !main_rank) ? ProgressStyle::none : ctx.verbosity.progress_style());
  const lbm::LbmPermeabilityReport r = lbm::measure_permeability_lbm(packing, flow, permeameter, opt, &progress);
  progress.finish();
  for (const auto& a : r.axes)
    if (!a.solve.converged)
      spdlog::warn("perm lbm: axis {}: not converged after {} iterations (relative change {:.2e}, flux balance "
                   "{:.2e})", axis_name[a.axis], a.solve.iterations, a.solve.relative_change, a.solve.flux_balance);
  if (!main_rank) return 0;
  if (!o.output.empty()) write_fields(o.output, o, r, resolved_yaml);
  if (o.json) fmt::print("{}\n", json_report(o, r, read_s).dump(2));
  else fmt::print("{}", text_report(o, r, read_s));
  return r.axes.empty() || std::all_of(r.axes.begin(), r.axes.end(), [](const auto& a) { return a.solve.converged; }) ? 0 : 1;
}

}  // namespace p2f::app
