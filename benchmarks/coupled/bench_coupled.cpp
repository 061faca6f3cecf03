/// \file Coupled DEM-PFV step cost against a dry DEM step on the same dense packing.
///
///   bench_coupled <packing.txt|.h5> <steps> <threads> [viscosity (1e-3 Pa s)]
///                 [solve_interval (0: automatic)] [coupling threads (1, or 2: contacts beside the solve)]
///
/// Arguments are parsed by CLI11 (--help lists them); a missing or malformed one is an error
/// (exit code 2).
///
/// Loads the packing (e.g. benchmarks/results/packings/dem_<kind>_<n>.txt from bench_dem make),
/// builds a DemEngine (E = 1e7, alpha = 0.5, friction 30 deg, density 2500, fixed frictionless
/// walls at the packing's box, damping 0.2, automatic step), times `steps` dry steps, then
/// `steps` coupled steps (water by default, drained top face, impermeable elsewhere, CHOLMOD:
/// one factorisation per mesh, one back-substitution per step) split into DEM, volume rates,
/// solve, forces, and the first mesh (triangulation + geometry + operators + analysis +
/// factorisation + drag-rate estimate). Prints one CSV line (header with P2F_BENCH_HEADER=1):
///   n,threads,solve_interval,steps,cells,dry_ms,coupled_ms,dem_ms,volume_rates_ms,solve_ms,forces_ms,
///   first_mesh_s,remeshes,remesh_s,ratio,dt_dry,dt_coupled,drag_rate
/// coupled_ms is a step between remeshes: the remesh tolerance is lifted for the timed steps
/// (remeshes and remesh_s stay 0 but are reported).

#include "core/timer.hpp"
#include "dem/engine.hpp"
#include "io/packing_file.hpp"
#include "sim/coupled_flow.hpp"

#include "bench_cli.hpp"
#include <optional>
#include <algorithm>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <numbers>
#include <string>

using namespace p2f;

int main(int argc, char** argv) {
  std::string packing_path;
  long steps = 0;
  int threads = 1;
  pfv::FlowParams flow;
  sim::CouplingParams cp;
  CLI::App app{"bench_coupled: cost of a coupled DEM-PFV step against a dry DEM step on the same packing;\n"
               "one CSV line on stdout (header with P2F_BENCH_HEADER=1)"};
  app.add_option("packing", packing_path, "Packing file (.txt or .h5)")->required()->check(CLI::ExistingFile);
  app.add_option("steps", steps, "Timed steps, dry and coupled")->required();
  app.add_option("threads", threads, "DEM threads")->required();
  app.add_option("viscosity", flow.viscosity, "Fluid viscosity [Pa s]")->capture_default_str();
  app.add_option("solve_interval", cp.solve_interval, "Steps between pressure solves (0: automatic)")
      ->capture_default_str();
  app.add_option("coupling_threads", cp.threads, "Coupling threads (1, or 2: contacts beside the solve)")
      ->capture_default_str();
  app.footer("Environment: P2F_BENCH_HEADER (set: print the CSV header first)");
  if (const std::optional<int> rc = p2f::bench::parse_arguments(app, argc, argv)) return *rc;
  spdlog::set_level(spdlog::level::warn);
  const particles::Packing p = io::read_packing_any(packing_path);
  // The cost between remeshes: no remesh during the timed steps (a remesh costs first_mesh_s;
  // the 200 000 packing's seam relaxes by more than the default tolerance within 30 steps).
  cp.remesh_displacement = 1e9;
  particles::Material material;
  material.friction_angle = 30.0 * std::numbers::pi / 180.0;
  dem::DemParams dp;
  dp.threads = threads;
  dem::DemEngine dry(p.spheres, p.box, material, dp);
  dry.run(20);
  Stopwatch clock;
  dry.run(steps);
  const double dry_s = clock.seconds();

  dem::DemEngine wet(p.spheres, p.box, material, dp);
  wet.run(20);
  linalg::SolverParams solver;
  solver.kind = linalg::SolverKind::cholmod;
  sim::CoupledFlow coupled(flow, cp, solver);
  pfv::BoundaryConditions bc{};
  bc[z_max] = {true, 0.0};
  coupled.set_conditions(bc);
  clock.restart();
  coupled.remesh(wet);
  const double first_mesh_s = clock.seconds();
  const sim::CouplingTimes before = coupled.times();
  double dem_s = 0;
  std::vector<double> step_s;
  step_s.reserve(static_cast<std::size_t>(steps));
  clock.restart();
  for (long i = 0; i < steps; ++i) {
    Stopwatch whole;
    coupled.before_step(wet);
    Stopwatch d;
    if (!wet.step().ok()) {
      fmt::print(stderr, "unstable\n");
      return 1;
    }
    dem_s += d.seconds();
    step_s.push_back(whole.seconds());
  }
  std::sort(step_s.begin(), step_s.end());
  if (!step_s.empty())
    fmt::print(stderr, "step percentiles [ms]: p10 {:.4f} p50 {:.4f} p90 {:.4f}\n", step_s[step_s.size() / 10] * 1e3,
               step_s[step_s.size() / 2] * 1e3, step_s[step_s.size() * 9 / 10] * 1e3);
  const sim::CouplingTimes& t = coupled.times();
  const double remesh_s = t.remesh - before.remesh;  // remeshes during the timed steps
  const double coupled_s = clock.seconds() - remesh_s;
  const pfv::FlowSolution& last = coupled.solution();
  fmt::print(stderr, "last solve: {}; assemble {:.3g} s, fluxes {:.3g} s\n", last.solver.summary(), last.assemble_s,
             last.flux_s);
  if (std::getenv("P2F_BENCH_HEADER"))
    fmt::print("n,threads,solve_interval,steps,cells,dry_ms,coupled_ms,dem_ms,volume_rates_ms,solve_ms,forces_ms,first_mesh_s,"
               "remeshes,remesh_s,ratio,dt_dry,dt_coupled,drag_rate\n");
  const double ms = 1e3 / static_cast<double>(steps);
  fmt::print("{},{},{},{},{},{:.4g},{:.4g},{:.4g},{:.4g},{:.4g},{:.4g},{:.4g},{},{:.4g},{:.3g},{:.4g},{:.4g},{:.4g}\n",
             p.spheres.n(), threads, coupled.solve_interval(), steps, coupled.mesh().n_cells(), dry_s * ms, coupled_s * ms, dem_s * ms,
             (t.volume_rates - before.volume_rates) * ms, (t.solve - before.solve) * ms,
             (t.forces - before.forces) * ms, first_mesh_s, t.remeshes - before.remeshes, remesh_s, coupled_s / dry_s, dry.time_step(),
             wet.time_step(), coupled.drag_rate());
  return 0;
}
