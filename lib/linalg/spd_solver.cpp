/// \file The solver interface: parameters, report, backend choice.
///
/// Choice of `default_direct_max_unknowns` = 2e5 (SolverKind::automatic), from
/// benchmarks/linalg on PFV-shaped systems, relative tolerance 1e-10, on the 2-core reference
/// machine (AMD EPYC VM, OpenBLAS 0.3.21 with 2 threads, CHOLMOD 3.0.14, hypre 2.26), wall-clock
/// seconds with other builds running (+-30 %); benchmarks/linalg/reference_2core.csv has the rows:
///
///   unknowns | CHOLMOD analyse factorise solve   factor  | AMG-CG setup solve (its) heap
///   9.4e3    |         0.08    0.06      0.0007  3.5 MB  |        0.009 0.021 (23)  2.4 MB
///   9.7e4    |         0.71    0.80      0.016   66 MB   |        0.11  0.21  (25)  25 MB
///   1.96e5   |         1.6     2.0       0.038   165 MB  |        0.36  0.60  (26)  51 MB
///   2.9e5    |         3.8     2.1       0.049   285 MB  |        0.40  0.62  (26)  77 MB
///   9.9e5    |         8.7     15.5      0.20    1.46 GB |        1.7   2.3   (28)  260 MB
///
/// AMG-CG grows linearly. CHOLMOD's factor grows like n^(4/3) and its factorisation time like
/// n^1.3 here (n^2 flops for 3-D nested dissection, partly absorbed by BLAS-3 running faster on
/// larger supernodes), but once the factor exists a direct solve is 10-15 times
/// cheaper than an AMG-CG solve: with the pattern analysed once per mesh, a factorisation pays
/// for itself after about 3 solves up to 3e5 unknowns, 7 at 1e6. It also gives residuals of
/// 1e-15, i.e. mass balance to round-off (docs/model.md section 4), whatever the conductance
/// contrast, and certifies singularity. Up to 2e5 unknowns (about 30 000 particles) the first
/// analysis + factorisation stays under ~4 s and ~200 MB, so the direct backend is the
/// default there; beyond, memory and factorisation time grow superlinearly (1.5 GB and ~24 s
/// at 1e6 against 260 MB and 4 s for AMG-CG) and AMG-CG is the safer default. On machines with
/// more cores CHOLMOD's BLAS-3 work scales and hypre (built without OpenMP) does not: raise
/// `direct_max_unknowns` there.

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
  if (std::isnan(relative_residual))
    text += ", residual not recomputed (the factor's first solve was backward stable)";
  else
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
