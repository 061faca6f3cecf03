#pragma once
/// \file What every backend shares: the analyse / factorise / solve state machine, the input
/// checks, the timings and the report. A backend implements the three `*_impl` steps only and
/// may assume their inputs passed the checks of matrix_checks.hpp.

#include "linalg/detail/matrix_checks.hpp"
#include "linalg/spd_solver.hpp"

namespace p2f::linalg::detail {

/// What a backend's solve step returns.
struct SolveOutcome {
  Status status;
  int iterations = 0;              ///< CG iterations or refinement steps [-].
  double relative_residual = 0.0;  ///< True ||b - A x||_2 / ||b||_2 [-].
};

/// Base of the backends (template-method pattern: the public calls are final here).
class SolverBase : public SpdSolver {
 public:
  Status analyse(const SparseMatrix& A) final;
  Status factorise(const SparseMatrix& A) final;
  Status solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) final;
  const SolveReport& report() const final { return report_; }

 protected:
  SolverBase(const SolverParams& params, SolverKind used);

  const SolverParams& params() const { return params_; }
  /// For backend-specific report fields (factor size, ordering).
  SolveReport& report_fields() { return report_; }

  /// Pattern-only work on a structurally valid matrix.
  virtual Status analyse_impl(const SparseMatrix& A) = 0;
  /// Numeric work on a matrix with the analysed pattern, finite values, positive diagonal.
  virtual Status factorise_impl(const SparseMatrix& A) = 0;
  /// Solve with finite b (b != 0) and x of b's size (the initial guess, finite, when
  /// uses_initial_guess()).
  virtual SolveOutcome solve_impl(const Eigen::VectorXd& b, Eigen::VectorXd& x) = 0;
  /// Whether solve_impl starts from the content of x (iterative backends).
  virtual bool uses_initial_guess() const = 0;

 private:
  enum class Stage { empty, analysed, factorised };

  Status finish(Status status);
  Status check_solve_inputs(const Eigen::VectorXd& b, Eigen::VectorXd& x) const;

  SolverParams params_;
  SolveReport report_;
  PatternFingerprint pattern_;
  Stage stage_ = Stage::empty;
};

}  // namespace p2f::linalg::detail
