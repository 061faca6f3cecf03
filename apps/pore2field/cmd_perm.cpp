#include "commands.hpp"
#include "perm_report.hpp"
#include "pore_output.hpp"

#include "core/error.hpp"
#include "core/timer.hpp"
#include "core/units.hpp"
#include "io/packing_file.hpp"
#include "config/scenario.hpp"
#include "pfv/permeability.hpp"
#include "sim/stages.hpp"
#ifdef P2F_HAVE_LBM
#include "cmd_perm_lbm.hpp"
#endif

#include <fmt/format.h>
#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

namespace p2f::app {

namespace {

/// `--axis` as the list of permeameter.axes.
std::string axes_value(const std::string& axis) {
  if (axis == "x") return "[0]";
  if (axis == "y") return "[1]";
  if (axis == "z") return "[2]";
  if (axis == "all") return "[0, 1, 2]";
  throw input_error({}, "--axis", axis, "must be x, y, z or all");
}

/// `--solver` as linear_solver.kind.
std::string solver_value(const std::string& s) {
  if (s == "auto") return "automatic";
  if (s == "cholmod") return "cholmod";
  if (s == "amg") return "amg_cg";
  throw input_error({}, "--solver", s, "must be auto, cholmod or amg");
}

/// Largest system `--solver auto` gives to CHOLMOD in `perm` [unknowns]: a permeameter solves
/// each mesh one to three times, and beyond ~50 000 unknowns (~8 000 spheres) one AMG-CG setup
/// and solve is cheaper than a Cholesky factorisation (docs/permeability.md), unlike the
/// coupled loop, which reuses a factor for many steps.
constexpr const char* perm_direct_max_unknowns = "50000";

/// The command's settings as a scenario: the packing loaded, then one permeameter stage; every
/// option an override of its key, read by the same rules as a YAML scenario.
config::Scenario perm_scenario(const PermOptions& o) {
  const std::vector<config::Override> overrides{
      {"stages.load.kind", "load", "perm"},
      {"stages.load.packing", o.packing, "PACKING", true},
      {"stages.permeameter.kind", "permeameter", "perm"},
      {"flow.viscosity", o.viscosity, "--viscosity"},
      {"permeameter.pressure_drop", o.pressure_drop, "--dp"},
      {"permeameter.axes", axes_value(o.axis), "--axis"},
      {"permeameter.tensor", o.tensor ? "true" : "false", "--tensor"},
      {"linear_solver.kind", solver_value(o.solver), "--solver"},
      {"linear_solver.relative_tolerance", fmt::format("{}", o.tolerance), "--tolerance"},
      {"linear_solver.direct_max_unknowns", perm_direct_max_unknowns, "perm"}};
  return config::parse_scenario("", "pore2field perm", overrides);
}

std::string text_report(const PermOptions& o, const sim::StageReport& rep, double read_s) {
  std::string out = fmt::format("pore2field perm {}\n", o.packing) + rep.text;
  out += fmt::format("  {:<26} {}\n", "times", times_text(read_s, rep.permeability->times));
  out += fmt::format("  {:<26} {:.1f} MB\n", "peak memory", static_cast<double>(peak_memory_bytes()) / 1e6);
  return out;
}

nlohmann::json json_report(const PermOptions& o, const pfv::PermeabilityReport& r, double read_s) {
  const auto& m = r.measures;
  nlohmann::json j;
  j["file"] = o.packing;
  j["n_spheres"] = m.n_spheres;
  j["n_hidden_spheres"] = r.n_hidden_spheres;
  j["n_cells"] = r.n_cells;
  j["n_pores"] = r.n_pores;
  j["n_throats"] = r.n_throats;
  const auto& g = r.geometry;
  j["geometry"] = {{"merged_throats", g.n_merged_throats},
                   {"merged_coincident", g.n_merged_throats - g.n_short_circuits},
                   {"short_circuits", g.n_short_circuits},
                   {"blocked_throats", g.n_blocked_throats},
                   {"negligible_throats", g.n_negligible_throats},
                   {"negative_void_cells", g.n_negative_void}};
  put_packing_measures(j, m);
  for (const auto& a : r.axes) {
    nlohmann::json x =
        axis_json(a.axis, a.K, a.K_star, a.hydraulic_conductivity, a.inflow, a.outflow, a.mass_balance);
    x["solver"] = std::string(linalg::to_string(a.flow.solver.used));
    x["iterations"] = a.flow.solver.iterations;
    x["relative_residual"] = a.flow.solver.relative_residual;
    x["isolated_cells"] = a.flow.n_isolated_cells;
    j["axes"].push_back(x);
  }
  j["periodic"] = r.periodic;
  if (r.tensor) {
    const auto& t = *r.tensor;
    nlohmann::json K = nlohmann::json::array(), dirs = nlohmann::json::array();
    for (int a = 0; a < 3; ++a) {
      K.push_back({t.K(a, 0), t.K(a, 1), t.K(a, 2)});
      dirs.push_back({t.directions(0, a), t.directions(1, a), t.directions(2, a)});
    }
    j["tensor"] = {{"K", K}, {"full", t.full}, {"asymmetry", t.asymmetry},
                   {"eigenvalues", {t.eigenvalues[0], t.eigenvalues[1], t.eigenvalues[2]}},
                   {"principal_directions", dirs}};
  }
  put_estimates_and_times(j, r.estimates, read_s, r.times);
  return j;
}

}  // namespace

int perm(const PermOptions& o, const Context& ctx) {
  if (o.walls != "slip" && o.walls != "no-slip") throw input_error({}, "--walls", o.walls, "must be slip or no-slip");
  if (o.model != "pfv" && o.model != "lbm") throw input_error({}, "--model", o.model, "must be pfv or lbm");
  const config::Scenario sc = perm_scenario(o);
  if (o.model == "lbm") {
#ifdef P2F_HAVE_LBM
    return perm_lbm(o, sc.flow, sc.permeameter, sc.resolved_yaml, ctx);
#else
    throw input_error({}, "--model", o.model,
                      "this build has no lattice-Boltzmann model: install the Debian package libplb-dev "
                      "(Palabos, AGPL-3.0) and rebuild (bash scripts/build)");
#endif
  }
  if (o.walls != "slip")
    throw input_error({}, "--walls", o.walls,
                      "the PFV permeameter has slip lateral walls only so far; no-slip walls exist in --model lbm");
  if (!o.output.empty()) add_log_file(std::filesystem::path(o.output).replace_extension(".log").string());
  io::FileMetadata meta;
  meta.resolved_config = sc.resolved_yaml;
  const ProgressStyle style = o.json ? ProgressStyle::none : ctx.verbosity.progress_style();
  sim::Sample sample;
  Stopwatch clock;
  sim::run_stage(sc, sc.stages.at(0), sample, meta, style);  // load
  const double read_s = clock.seconds();
  spdlog::debug("perm: read {} spheres in {:.3f} s", sample.packing.spheres.n(), read_s);
  const sim::StageReport rep = sim::run_stage(sc, sc.stages.at(1), sample, meta, style);  // permeameter
  if (!o.output.empty()) write_permeability_output(o.output, sample.packing, *rep.permeability, sc.resolved_yaml, ctx);
  if (o.json) fmt::print("{}\n", json_report(o, *rep.permeability, read_s).dump(2));
  else fmt::print("{}", text_report(o, rep, read_s));
  return 0;
}

}  // namespace p2f::app
