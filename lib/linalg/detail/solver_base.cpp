#include "linalg/detail/solver_base.hpp"

#include "core/timer.hpp"

#include <fmt/format.h>

#include <cassert>

namespace p2f::linalg::detail {

SolverBase::SolverBase(const SolverParams& params, SolverKind used) : params_(params) {
  report_.used = used;
}

Status SolverBase::finish(Status status) {
  report_.status = status;
  return status;
}

Status SolverBase::analyse(const SparseMatrix& A) {
  const Stopwatch clock;
  stage_ = Stage::empty;
  Status status = check_structure(A);
  if (status.ok()) {
    pattern_ = fingerprint(A);
    status = analyse_impl(A);
  }
  if (status.ok()) stage_ = Stage::analysed;
  report_.analyse_s = clock.seconds();
  return finish(std::move(status));
}

Status SolverBase::factorise(const SparseMatrix& A) {
  const Stopwatch clock;
  if (stage_ == Stage::empty)
    return finish(Status::failure(StatusCode::invalid_input,
                                  "linalg: factorise() called before a successful analyse()"));
  stage_ = Stage::analysed;  // the previous factorisation is gone whatever happens below
  if (!(A.isCompressed() && fingerprint(A) == pattern_))
    return finish(Status::failure(
        StatusCode::invalid_input,
        fmt::format("linalg: the {} x {} matrix with {} entries does not have the analysed "
                    "pattern ({} unknowns, {} entries); call analyse() for a new pattern",
                    A.rows(), A.cols(), A.nonZeros(), pattern_.n_rows, pattern_.n_nonzeros)));
  Status status = check_values(A);
  assert((!status.ok() || is_symmetric(A)) && "linalg: the matrix must be symmetric");
  if (status.ok()) status = factorise_impl(A);
  if (status.ok()) stage_ = Stage::factorised;
  report_.factorise_s = clock.seconds();
  return finish(std::move(status));
}

Status SolverBase::check_solve_inputs(const Eigen::VectorXd& b, Eigen::VectorXd& x) const {
  if (stage_ != Stage::factorised)
    return Status::failure(StatusCode::invalid_input,
                           "linalg: solve() called without a successful factorise()");
  if (b.size() != pattern_.n_rows)
    return Status::failure(StatusCode::invalid_input,
                           fmt::format("linalg: the right-hand side has {} entries (the matrix "
                                       "has {} unknowns)",
                                       b.size(), pattern_.n_rows));
  if (Status s = check_finite(b, "b"); !s.ok()) return s;
  if (x.size() != b.size()) {
    x.setZero(b.size());
    return Status::success();
  }
  return uses_initial_guess() ? check_finite(x, "x (initial guess)") : Status::success();
}

Status SolverBase::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  const Stopwatch clock;
  report_.iterations = 0;
  report_.relative_residual = 0.0;
  Status status = check_solve_inputs(b, x);
  if (status.ok() && b.squaredNorm() == 0.0) {
    x.setZero();  // the exact solution; ||b|| = 0 would make the relative residual 0/0
  } else if (status.ok()) {
    SolveOutcome outcome = solve_impl(b, x);
    report_.iterations = outcome.iterations;
    report_.relative_residual = outcome.relative_residual;
    status = std::move(outcome.status);
  }
  report_.solve_s = clock.seconds();
  return finish(std::move(status));
}

}  // namespace p2f::linalg::detail
