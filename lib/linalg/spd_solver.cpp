/// \file The solver interface: parameters, report, backend choice.
///
/// Choice of `default_direct_max_unknowns` = 1e5 (SolverKind::automatic), from
/// benchmarks/linalg (PFV-shaped systems, relative tolerance 1e-10; 2-core AMD EPYC VM, OpenBLAS
/// 2 threads, CHOLMOD 3.0.14, hypre 2.26; wall-clock seconds on a machine shared with other
/// builds, so +-30 %; reference_2core.csv holds the full rows):
///
///   unknowns | CHOLMOD analyse  factorise  solve  factor   | AMG-CG setup  solve (its)  memory
///   9.4e3    |         0.07     0.04       0.0007 3.5 MB   |        0.010  0.016 (23)   2.4 MB
///   9.7e4    |         1.0      0.92       0.022  66 MB    |        0.18   0.31  (25)   25 MB
///   1.96e5   |         2.6      3.7        0.043  165 MB   |        0.40   0.60  (26)   51 MB
///   2.9e5    |         3.5      5.1        0.26   285 MB   |        0.76   0.99  (26)   77 MB
///   9.9e5    |         15       28         0.45   1.46 GB  |        2.9    3.8   (28)   260 MB
///
/// AMG-CG grows linearly; CHOLMOD's factor grows like n^(4/3) and its factorisation faster
/// than n^1.5 (nested dissection in 3-D). Once the factor exists a direct solve is 10-15 times
/// cheaper than an AMG-CG solve, so the direct backend pays off when the coupled loop reuses a
/// factorisation for several solves: break-even at about 3 solves per factorisation at 1e5
/// unknowns, 6 at 2e5-3e5, 8-14 at 1e6. It also gives residuals of 1e-15 (mass balance to
/// round-off, docs/MODEL.md section 4) whatever the conductance contrast. Up to 1e5 unknowns
/// (about 15 000 particles) it costs at most ~2 s and ~100 MB per analysis + factorisation, so
/// it is the default there; above, the factor passes 150 MB, a factorisation takes seconds to
/// tens of seconds, and AMG-CG is the safer default. On machines with more cores CHOLMOD's
/// BLAS-3 work scales and hypre (built without OpenMP) does not: raise `direct_max_unknowns`.

#include "linalg/spd_solver.hpp"

#include "linalg/detail/backends.hpp"

#include <fmt/format.h>

#include <cmath>

namespace p2f::linalg {

std::string_view to_string(SolverKind kind) {
  switch (kind) {
    case SolverKind::automatic: return "automatic";
    case SolverKind::cholmod: return "cholmod";
    case SolverKind::amg_cg: return "amg_cg";
  }
  return "unknown";
}

SolverKind solver_kind_from_string(std::string_view name) {
  for (const SolverKind kind : {SolverKind::automatic, SolverKind::cholmod, SolverKind::amg_cg})
    if (name == to_string(kind)) return kind;
  throw input_error({}, "linear_solver.kind", name, "must be one of automatic, cholmod, amg_cg");
}

void SolverParams::validate() const {
  if (kind != SolverKind::automatic && kind != SolverKind::cholmod && kind != SolverKind::amg_cg)
    throw input_error({}, "linear_solver.kind", std::to_string(static_cast<int>(kind)),
                      "must be one of automatic, cholmod, amg_cg");
  if (!(relative_tolerance > 0.0 && relative_tolerance < 1.0))
    throw input_error({}, "linear_solver.relative_tolerance", fmt::format("{}", relative_tolerance),
                      "must be in (0, 1)");
  if (max_iterations < 1)
    throw input_error({}, "linear_solver.max_iterations", std::to_string(max_iterations),
                      "must be >= 1");
  if (max_refinement_steps < 0)
    throw input_error({}, "linear_solver.max_refinement_steps",
                      std::to_string(max_refinement_steps), "must be >= 0");
  if (threads < 0)
    throw input_error({}, "linear_solver.threads", std::to_string(threads),
                      "must be >= 0 (0: keep the BLAS default)");
  if (direct_max_unknowns < 0)
    throw input_error({}, "linear_solver.direct_max_unknowns",
                      std::to_string(direct_max_unknowns), "must be >= 0");
}

std::string SolveReport::summary() const {
  std::string text(to_string(used));
  if (!ordering.empty()) text += fmt::format(" ({})", ordering);
  text += fmt::format(": {}", to_string(status.code));
  if (!status.ok()) text += fmt::format(" ({})", status.message);
  text += fmt::format(", residual {:.2g} after {} {}", relative_residual, iterations,
                      used == SolverKind::amg_cg ? "iterations" : "refinement steps");
  text += fmt::format("; analyse {:.3g} s, factorise {:.3g} s, solve {:.3g} s", analyse_s,
                      factorise_s, solve_s);
  if (factor_bytes > 0) text += fmt::format(", factor {:.1f} MB", factor_bytes / 1e6);
  return text;
}

SolverKind SpdSolver::choose_kind(const SolverParams& params, std::int64_t n_unknowns) {
  if (params.kind != SolverKind::automatic) return params.kind;
  return n_unknowns <= params.direct_max_unknowns ? SolverKind::cholmod : SolverKind::amg_cg;
}

std::unique_ptr<SpdSolver> SpdSolver::create(const SolverParams& params,
                                             std::int64_t n_unknowns) {
  params.validate();
  if (n_unknowns < 0)
    throw input_error({}, "n_unknowns", std::to_string(n_unknowns), "must be >= 0");
  switch (choose_kind(params, n_unknowns)) {
    case SolverKind::amg_cg: return detail::make_amg_cg_solver(params);
    case SolverKind::cholmod:
    case SolverKind::automatic: break;
  }
  return detail::make_cholmod_solver(params);
}

Status SpdSolver::compute(const SparseMatrix& A) {
  if (Status s = analyse(A); !s.ok()) return s;
  return factorise(A);
}

}  // namespace p2f::linalg
