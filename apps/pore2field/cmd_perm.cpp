#include "commands.hpp"
#include "perm_report.hpp"
#include "pore_output.hpp"

#include "core/error.hpp"
#include "core/timer.hpp"
#include "core/units.hpp"
#include "io/packing_file.hpp"
#include "pfv/permeability.hpp"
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

double quantity_option(const std::string& option, const std::string& text, const units::Dimension& dim) {
  std::string error;
  const auto v = units::parse_as(text, dim, error);
  if (!v) throw input_error({}, option, text, error);
  return *v;
}

std::vector<int> parse_axes(const std::string& axis) {
  if (axis == "x") return {0};
  if (axis == "y") return {1};
  if (axis == "z") return {2};
  if (axis == "all") return {0, 1, 2};
  throw input_error({}, "--axis", axis, "must be x, y, z or all");
}

linalg::SolverKind parse_solver(const std::string& s) {
  if (s == "auto") return linalg::SolverKind::automatic;
  if (s == "cholmod") return linalg::SolverKind::cholmod;
  if (s == "amg") return linalg::SolverKind::amg_cg;
  throw input_error({}, "--solver", s, "must be auto, cholmod or amg");
}

/// Largest system `--solver auto` gives to CHOLMOD in `perm` [unknowns].
constexpr std::int64_t perm_direct_max_unknowns = 50000;
/// Above this porosity, and at this size ratio or more, perm warns that the model leaves its
/// range (docs/validation.md section 3: simple cubic arrays; fines added to a coarse packing).
constexpr double loose_porosity = 0.5;
constexpr double bimodal_size_ratio = 8.0;

std::string text_report(const PermOptions& o, const pfv::PermeabilityReport& r, double read_s) {
  const auto& m = r.measures;
  std::string out = fmt::format("pore2field perm {}\n", o.packing);
  auto row = [&out](const std::string& k, const std::string& v) { out += fmt::format("  {:<26} {}\n", k, v); };
  row("spheres", fmt::format("{} ({} hidden)", m.n_spheres, r.n_hidden_spheres));
  row("cells / pores / throats", fmt::format("{} / {} / {}", r.n_cells, r.n_pores, r.n_throats));
  row("porosity", fmt::format("{:.6f}", m.porosity));
  row("D* = V_void / S_wetted", fmt::format("{:.6g} m", m.d_star));
  row("d10 / Sauter diameter", fmt::format("{:.6g} m / {:.6g} m", m.d10, m.sauter_diameter));
  for (const auto& a : r.axes) {
    out += fmt::format("axis {}:\n", axis_name[a.axis]);
    row("K", fmt::format("{:.6e} m^2", a.K));
    row("K*", fmt::format("{:.6g}", a.K_star));
    row("hydraulic conductivity", fmt::format("{:.6e} m/s", a.hydraulic_conductivity));
    row("Q_in / Q_out", fmt::format("{:.6e} / {:.6e} m^3/s", a.inflow, a.outflow));
    row("mass balance", fmt::format("{:.2e}", a.mass_balance));
    row("solver", a.flow.solver.summary());
    if (a.flow.n_isolated_cells > 0)
      row("isolated cells", fmt::format("{} ({:.3e} m^3 of void, no flux)", a.flow.n_isolated_cells,
                                        a.flow.isolated_void_volume));
  }
  out += estimates_text("PFV", r.estimates, r.axes.front().K);
  out += fmt::format("  {:<26} {}\n", "geometry", r.geometry_summary);
  row("times", times_text(read_s, r.times));
  row("peak memory", fmt::format("{:.1f} MB", static_cast<double>(peak_memory_bytes()) / 1e6));
  return out;
}

/// Where the pore-throat model is known to be wrong by more than its usual 10-20 %
/// (docs/validation.md section 3): loose packings and strongly bimodal ones.
void warn_outside_model_range(const particles::Packing& packing, const pfv::PermeabilityReport& r) {
  const double porosity = r.measures.porosity;
  if (porosity > loose_porosity)
    spdlog::warn("perm: porosity {:.3f} is above the model's range (dense packings): the pore-throat model "
                 "overestimates loose packings, x1.4 at porosity 0.55 and x2 at 0.66 on simple cubic arrays "
                 "(docs/validation.md)", porosity);
  const auto& radius = packing.spheres.radius;
  if (radius.empty()) return;
  const auto [lo, hi] = std::minmax_element(radius.begin(), radius.end());
  if (*lo > 0 && *hi / *lo >= bimodal_size_ratio)
    spdlog::warn("perm: size ratio {:.3g}: small spheres loose in large pores split them into cells that "
                 "conduct too much (K x1.25 at ratio 10 and x1.56 at 20 when fines are added to a coarse "
                 "packing, where the exact K can only fall; docs/validation.md)", *hi / *lo);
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
  put_estimates_and_times(j, r.estimates, read_s, r.times);
  return j;
}

}  // namespace

int perm(const PermOptions& o, const Context& ctx) {
  pfv::FlowParams flow;
  flow.viscosity = quantity_option("--viscosity", o.viscosity, units::viscosity);
  pfv::PermeameterParams permeameter;
  permeameter.axes = parse_axes(o.axis);
  permeameter.pressure_drop = quantity_option("--dp", o.pressure_drop, units::pressure);
  if (o.walls != "slip" && o.walls != "no-slip") throw input_error({}, "--walls", o.walls, "must be slip or no-slip");
  if (o.model == "lbm") {
#ifdef P2F_HAVE_LBM
    return perm_lbm(o, flow, permeameter, ctx);
#else
    throw input_error({}, "--model", o.model,
                      "this build has no lattice-Boltzmann model: install the Debian package libplb-dev "
                      "(Palabos, AGPL-3.0) and rebuild (bash scripts/build)");
#endif
  }
  if (o.model != "pfv") throw input_error({}, "--model", o.model, "must be pfv or lbm");
  if (o.walls != "slip")
    throw input_error({}, "--walls", o.walls,
                      "the PFV permeameter has slip lateral walls only so far; no-slip walls exist in --model lbm");
  linalg::SolverParams solver;
  solver.kind = parse_solver(o.solver);
  solver.relative_tolerance = o.tolerance;
  // A permeameter solves each mesh one to three times: beyond ~50 000 unknowns (~8 000
  // spheres) one AMG-CG setup and solve is cheaper than a Cholesky factorisation
  // (docs/permeability.md), unlike the coupled loop, which reuses a factor for many steps.
  solver.direct_max_unknowns = perm_direct_max_unknowns;
  solver.validate();

  if (!o.output.empty()) add_log_file(std::filesystem::path(o.output).replace_extension(".log").string());
  Stopwatch clock;
  const particles::Packing packing = io::read_packing_any(o.packing);
  const double read_s = clock.seconds();
  spdlog::debug("perm: read {} spheres in {:.3f} s", packing.spheres.n(), read_s);
  Progress progress("perm", 2 + static_cast<std::int64_t>(permeameter.axes.size()), "phases",
                    o.json ? ProgressStyle::none : ctx.verbosity.progress_style());
  const pfv::PermeabilityReport r = pfv::measure_permeability(packing, flow, permeameter, solver, &progress);
  for (const auto& a : r.axes) {
    if (a.flow.n_isolated_cells > 0)
      spdlog::warn("perm: axis {}: {} cells ({:.3e} m^3 of void) have no path to an imposed pressure and "
                   "carry no flux", axis_name[a.axis], a.flow.n_isolated_cells, a.flow.isolated_void_volume);
    if (a.mass_balance > 1e-8)
      spdlog::warn("perm: axis {}: mass balance {:.2e}; tighten --tolerance", axis_name[a.axis], a.mass_balance);
  }
  warn_outside_model_range(packing, r);
  if (!o.output.empty()) {
    const std::string options = fmt::format(
        "perm:\n  packing: \"{}\"\n  axis: {}\n  viscosity: {:.17g}\n  pressure_drop: {:.17g}\n"
        "  solver: {}\n  tolerance: {:.17g}\n",
        o.packing, o.axis, flow.viscosity, permeameter.pressure_drop, o.solver, o.tolerance);
    write_permeability_output(o.output, packing, r, options, ctx);
  }
  if (o.json) fmt::print("{}\n", json_report(o, r, read_s).dump(2));
  else fmt::print("{}", text_report(o, r, read_s));
  return 0;
}

}  // namespace p2f::app
