/// \file The solver interface: parameters, report, backend choice.
///
/// Choice of `default_direct_max_unknowns` (SolverKind::automatic): MEASUREMENTS_PLACEHOLDER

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
