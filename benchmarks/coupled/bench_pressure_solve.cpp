/// \file The per-step pressure solve of a coupled run alone, on a real pore mesh: what one
/// coupled step costs in PoreFlow::solve (right-hand side, back-substitution, face flows and
/// mass balance) once the factor is built, without the DEM around it.
///
///   bench_pressure_solve <packing.txt|.h5> [solves (2000)] [rounds (5)] [threads (1)]
///
/// Triangulates the packing, drains the face z_max (impermeable elsewhere, incompressible: the
/// oedometer case), factorises once, then runs `rounds` rounds of `solves` solves, each with
/// new cell volume rates (a fixed pseudo-random sequence), and prints one CSV line:
///   n,cells,unknowns,factor_mb,best_us,median_us,worst_round_us,sweeps_us
/// best/median/worst_round_us: the mean solve of the fastest, median and slowest round;
/// sweeps_us: the fastest round's mean time inside the solver (SolveReport::solve_s).
/// Timing with OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1. The floor of the sweeps: two reads of
/// factor_mb at the rate bench_stream reports for that size.
/// Arguments are parsed by CLI11 (--help lists them); a missing or malformed one is an error
/// (exit code 2).

#include "core/timer.hpp"
#include "io/packing_file.hpp"
#include "pfv/pore_flow.hpp"
#include "pfv/pore_geometry.hpp"
#include "triangulation/triangulate.hpp"

#include "bench_cli.hpp"
#include <optional>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

using namespace p2f;

int main(int argc, char** argv) {
  std::string packing_path;
  long solves = 2000;
  long rounds = 5;
  int threads = 1;
  CLI::App app{"bench_pressure_solve: the per-step pressure solve of a coupled run alone, on the packing's pore mesh;\n"
               "one CSV line (with its header) on stdout"};
  app.add_option("packing", packing_path, "Packing file (.txt or .h5)")->required()->check(CLI::ExistingFile);
  app.add_option("solves", solves, "Solves per round")->capture_default_str();
  app.add_option("rounds", rounds, "Timed rounds")->capture_default_str();
  app.add_option("threads", threads, "Threads of the OpenMP team the solves run in")->capture_default_str();
  if (const std::optional<int> rc = p2f::bench::parse_arguments(app, argc, argv)) return *rc;
  spdlog::set_level(spdlog::level::warn);
  const particles::Packing p = io::read_packing_any(packing_path);
  const triangulation::PoreMesh mesh = triangulation::triangulate(p);
  const pfv::FlowParams params;
  const pfv::PoreGeometry geometry = pfv::compute_pore_geometry(mesh, p.spheres, params);
  linalg::SolverParams solver;
  solver.kind = linalg::SolverKind::cholmod;
  pfv::PoreFlow flow(mesh, geometry, solver);
  pfv::BoundaryConditions bc{};
  bc[triangulation::z_max] = {true, 0.0};

  // A few distinct right-hand sides, cycled: cells shrink and grow by up to 1e-12 m^3/s.
  const std::size_t n = mesh.n_cells();
  std::mt19937_64 random(42);
  std::uniform_real_distribution<Real> rate(-1e-12, 1e-12);
  std::vector<std::vector<Real>> rates(8, std::vector<Real>(n));
  for (auto& r : rates)
    for (Real& v : r) v = rate(random);
  pfv::TransientTerms terms;
  terms.volume_rate = rates[0];
  const pfv::FlowSolution first = flow.solve(bc, terms);  // analyse + factorise

  std::vector<double> round_us, sweeps_us;
  for (long r = 0; r < rounds; ++r) {
    double inside = 0.0;
    Stopwatch clock;
#pragma omp parallel num_threads(threads)
#pragma omp single
    for (long k = 0; k < solves; ++k) {
      terms.volume_rate = rates[static_cast<std::size_t>(k) % rates.size()];
      const pfv::FlowSolution s = flow.solve(bc, terms);
      inside += s.solver.solve_s;
    }
    round_us.push_back(clock.seconds() * 1e6 / static_cast<double>(solves));
    sweeps_us.push_back(inside * 1e6 / static_cast<double>(solves));
  }
  const auto fastest = static_cast<std::size_t>(std::min_element(round_us.begin(), round_us.end()) - round_us.begin());
  std::vector<double> sorted = round_us;
  std::sort(sorted.begin(), sorted.end());
  fmt::print("n,cells,unknowns,factor_mb,best_us,median_us,worst_round_us,sweeps_us\n");
  fmt::print("{},{},{},{:.3f},{:.2f},{:.2f},{:.2f},{:.2f}\n", p.spheres.n(), n, flow.n_pores(),
             static_cast<double>(first.solver.factor_bytes) / 1e6, sorted.front(), sorted[sorted.size() / 2],
             sorted.back(), sweeps_us[fastest]);
  return 0;
}
