/// \file Cost of the SPD solvers on PFV-shaped systems (linalg::pfv_like_system: random
/// geometric graph in the unit cube, ~7 neighbours per unknown, conductances over 3 decades,
/// Dirichlet pressure on the faces x = 0 and x = 1).
///
/// Usage: bench_linalg [--sizes 1e4,1e5,3e5] [--solvers cholmod,amg_cg] [--tolerance 1e-10]
///                     [--threads 0] [--solves 3] [--csv out.csv] [--json out.json]
/// Writes one CSV row per (size, solver) to stdout or --csv, and with --json the metadata
/// (commit, host, BLAS, threads) that scripts/plot_*.py print under the charts. Columns:
/// times from SolveReport [s] (solve_s: fastest of --solves cold solves), iterations,
/// relative_residual [-], factor_bytes / factor_nonzeros (CHOLMOD), memory_delta_bytes (heap
/// growth over create + analyse + factorise, both backends), peak_rss_bytes (process so far),
/// setup_cpu_s / solve_cpu_s (process CPU time, all threads [s]). A progress line per solve
/// goes to stderr. reference_2core.csv / .json: a run on the 2-core reference machine.
/// Options are parsed by CLI11 (--help lists them); an unknown or malformed one is an error
/// (exit code 2).

#include "core/build_info.hpp"
#include "core/provenance.hpp"
#include "core/timer.hpp"
#include "linalg/backend_info.hpp"
#include "linalg/model_problems.hpp"
#include "linalg/spd_solver.hpp"

#include "bench_cli.hpp"
#include <optional>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <malloc.h>

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <iostream>
#include <string>
#include <system_error>
#include <time.h>
#include <unistd.h>
#include <vector>

namespace {

using namespace p2f;
using namespace p2f::linalg;

struct Options {
  std::vector<std::int64_t> sizes{10000, 100000, 300000};
  std::vector<SolverKind> solvers{SolverKind::cholmod, SolverKind::amg_cg};
  double tolerance = 1e-10;
  int threads = 0;
  int solves = 3;
  std::string csv;
  std::string json;
};

/// Heap memory the process has allocated now (malloc'd, not yet freed) [bytes]; CHOLMOD,
/// hypre and Eigen all allocate through malloc.
long long heap_bytes() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<long long>(m.uordblks + m.hblkhd);
}

/// CPU time of the process so far, all threads [s]: less disturbed than wall-clock time on a
/// shared machine.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// The options (CLI11): fill `o`, and `sizes` / `solvers` that main converts into it.
void add_options(CLI::App& app, Options& o, std::vector<double>& sizes, std::vector<std::string>& solvers) {
  app.add_option("--sizes", sizes, "Points of the PFV-like systems (e.g. 1e4,1e5), comma-separated")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->capture_default_str();
  std::vector<std::string> kinds;
  for (const SolverKind kind : {SolverKind::automatic, SolverKind::cholmod, SolverKind::amg_cg})
    kinds.emplace_back(to_string(kind));
  app.add_option("--solvers", solvers, "Solvers to time, comma-separated")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->check(CLI::IsMember(kinds))
      ->capture_default_str();
  app.add_option("--tolerance", o.tolerance, "Relative residual of the iterative solvers")->capture_default_str();
  app.add_option("--threads", o.threads, "Solver threads (SolverParams::threads; 0: automatic)")->capture_default_str();
  app.add_option("--solves", o.solves, "Cold solves per system; the fastest is reported")->capture_default_str();
  app.add_option("--csv", o.csv, "CSV file to write (default: stdout)");
  app.add_option("--json", o.json, "JSON metadata file to write (commit, host, BLAS, threads)");
}

constexpr const char* csv_header =
    "solver,n_points,n_unknowns,nonzeros,status,analyse_s,factorise_s,solve_s,iterations,"
    "relative_residual,factor_bytes,factor_nonzeros,memory_delta_bytes,peak_rss_bytes,"
    "setup_cpu_s,solve_cpu_s";

/// Times one solver on one system; the solve time is the fastest of `o.solves` cold solves.
std::string run_one(const PfvLikeSystem& system, std::int64_t n_points, SolverKind kind,
                    const Options& o) {
  SolverParams params;
  params.kind = kind;
  params.relative_tolerance = o.tolerance;
  params.threads = o.threads;
  const long long memory_before = heap_bytes();
  const double cpu_start = cpu_seconds();
  auto solver = SpdSolver::create(params, system.matrix.rows());
  Status status = solver->compute(system.matrix);
  const double setup_cpu_s = cpu_seconds() - cpu_start;
  const long long memory_delta = heap_bytes() - memory_before;
  double solve_s = 0.0;
  double solve_cpu_s = 0.0;
  for (int k = 0; k < o.solves && status.ok(); ++k) {
    Eigen::VectorXd x;
    const double cpu_before = cpu_seconds();
    status = solver->solve(system.rhs, x);
    const double cpu = cpu_seconds() - cpu_before;
    solve_s = k == 0 ? solver->report().solve_s : std::min(solve_s, solver->report().solve_s);
    solve_cpu_s = k == 0 ? cpu : std::min(solve_cpu_s, cpu);
  }
  const SolveReport& r = solver->report();
  std::cerr << fmt::format("n = {}: {}\n", system.matrix.rows(), r.summary());
  return fmt::format("{},{},{},{},{},{:.4f},{:.4f},{:.4f},{},{:.3e},{},{:.0f},{},{},{:.4f},{:.4f}",
                     to_string(kind), n_points, system.matrix.rows(), system.matrix.nonZeros(),
                     to_string(status.code), r.analyse_s, r.factorise_s, solve_s, r.iterations,
                     r.relative_residual, r.factor_bytes, r.factor_nonzeros, memory_delta,
                     peak_memory_bytes(), setup_cpu_s, solve_cpu_s);
}

/// Starts MPI and hypre on a tiny system, so that their one-off start-up (about 0.5 s) is not
/// counted in the first AMG row.
void warm_up_amg() {
  const Stopwatch clock;
  SolverParams params;
  params.kind = SolverKind::amg_cg;
  auto solver = SpdSolver::create(params, 8);
  Eigen::VectorXd x;
  const SparseMatrix A = grid_laplacian(2, 2, 2);
  if (solver->compute(A).ok()) solver->solve(Eigen::VectorXd::Ones(8), x);
  std::cerr << fmt::format("MPI and hypre started in {:.2f} s\n", clock.seconds());
}

void write_json(const Options& o, int argc, char** argv) {
  const Provenance p = Provenance::current(argc, argv);
  const BackendInfo info = backend_info();
  nlohmann::ordered_json j;
  j["benchmark"] = "linalg";
  j["version"] = p.version;
  j["git_commit"] = p.git_commit;
  j["command_line"] = p.command_line;
  j["date"] = p.date;
  j["host"] = p.host;
  j["cores"] = sysconf(_SC_NPROCESSORS_ONLN);
  j["blas"] = info.blas_config;
  j["blas_threads"] = info.blas_threads;
  j["cholmod"] = info.cholmod_version;
  j["hypre"] = info.hypre_version;
  j["relative_tolerance"] = o.tolerance;
  std::ofstream out(o.json);
  if (!out) throw std::system_error(errno, std::generic_category(), fmt::format("cannot open file {}", o.json));
  out << j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << '\n';
  if (!out.flush()) throw std::system_error(errno, std::generic_category(), fmt::format("cannot write {}", o.json));
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::vector<double> sizes(o.sizes.begin(), o.sizes.end());
  std::vector<std::string> solvers;
  for (const SolverKind kind : o.solvers) solvers.emplace_back(to_string(kind));
  CLI::App app{"bench_linalg: cost of the SPD solvers on PFV-shaped systems; one CSV row per (size, solver)"};
  add_options(app, o, sizes, solvers);
  if (const std::optional<int> rc = p2f::bench::parse_arguments(app, argc, argv)) return *rc;
  try {
    o.sizes.clear();
    for (const double n : sizes) o.sizes.push_back(static_cast<std::int64_t>(n));
    o.solvers.clear();
    for (const auto& s : solvers) o.solvers.push_back(solver_kind_from_string(s));
    std::ofstream file;
    if (!o.csv.empty()) file.open(o.csv);
    std::ostream& csv = o.csv.empty() ? std::cout : file;
    std::cerr << backend_info().summary() << "\n";
    csv << csv_header << "\n";
    if (std::find(o.solvers.begin(), o.solvers.end(), SolverKind::amg_cg) != o.solvers.end())
      warm_up_amg();
    for (const std::int64_t n : o.sizes) {
      const Stopwatch clock;
      const PfvLikeSystem system = pfv_like_system({.n_points = n});
      std::cerr << fmt::format("n_points = {}: {} unknowns, {} dropped, built in {:.2f} s\n", n,
                               system.matrix.rows(), system.n_dropped, clock.seconds());
      for (const SolverKind kind : o.solvers) csv << run_one(system, n, kind, o) << std::endl;
    }
    if (!o.json.empty()) write_json(o, argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "bench_linalg: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
