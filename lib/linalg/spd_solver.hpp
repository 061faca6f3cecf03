#pragma once
/// \file Sparse symmetric positive definite (SPD) solvers behind one interface.
///
/// Solves A x = b for the pore pressure system of docs/model.md section 4
/// (sum_j g_ij (p_i - p_j) + beta_i p_i = q_i, Dirichlet pores eliminated), an SPD M-matrix
/// once every connected cluster touches an imposed pressure.
///
/// Life cycle, as Eigen's sparse solvers: `analyse()` once per sparsity pattern,
/// `factorise()` for every new set of values on that pattern, `solve()` for as many right-hand
/// sides as needed. Numerical failures are returned as a `p2f::Status` (never thrown, never an
/// abort); the last outcome and timings are kept in `report()`.
///
/// Matrix convention: **the full symmetric matrix** (both triangles stored), as an
/// `Eigen::SparseMatrix<double>` (column major, `int` indices) in compressed mode with sorted
/// inner indices (what `setFromTriplets()` and `makeCompressed()` give). The full matrix is what
/// a matrix-vector product and the AMG backend need; the direct backend reads only its lower
/// triangle. A matrix whose strictly lower and strictly upper triangles hold different numbers of
/// entries (e.g. a lower triangle only) is rejected with `invalid_input`; numerical symmetry is
/// asserted in debug builds only (docs/code_map.md "Conventions").
///
/// Backends: CHOLMOD supernodal LL' with METIS nested-dissection ordering (direct, factor
/// reused for every right-hand side), and hypre BoomerAMG-preconditioned conjugate gradients.

#include "core/error.hpp"
#include "linalg/solver_params.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace p2f::linalg {

/// The sparse matrix type every linalg function takes: column major, `int` indices.
using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;


/// Outcome and cost of the most recent call of each phase of one solver.
struct SolveReport {
  /// Backend in use (never `automatic`).
  SolverKind used = SolverKind::cholmod;
  /// Outcome of the most recent analyse(), factorise() or solve().
  Status status;
  /// Most recent solve: CG iterations (amg_cg) or refinement steps (cholmod) [-].
  int iterations = 0;
  /// Most recent solve: true relative residual ||b - A x||_2 / ||b||_2 [-], recomputed from
  /// the matrix (not the recursively updated CG residual); 0 when b = 0; NaN when not
  /// recomputed: a cholmod solve with a factor whose first solve was backward stable to
  /// round-off (the later ones are too).
  double relative_residual = 0.0;
  /// Wall-clock time of the most recent analyse() [s]: ordering and symbolic factorisation
  /// (cholmod), pattern checks only (amg_cg).
  double analyse_s = 0.0;
  /// Wall-clock time of the most recent factorise() [s]: numeric factorisation (cholmod),
  /// matrix copy and BoomerAMG setup (amg_cg).
  double factorise_s = 0.0;
  /// Wall-clock time of the most recent solve() [s].
  double solve_s = 0.0;
  /// Memory of the Cholesky factor L (values and integer structure) [bytes]; 0 for amg_cg,
  /// whose hierarchy size hypre does not report.
  long long factor_bytes = 0;
  /// Nonzeros of L counted by the symbolic analysis [-]; 0 for amg_cg.
  double factor_nonzeros = 0.0;
  /// Direct backend: CHOLMOD's estimate (min_i L_ii / max_i L_ii)^2 of the reciprocal
  /// condition number [-]. The pivots L_ii^2 lie in [lambda_min, lambda_max], so this is an
  /// upper bound of 1 / cond_2(A): a tiny value proves ill-conditioning. 0 for amg_cg.
  double reciprocal_condition = 0.0;
  /// Fill-reducing ordering the direct backend used ("metis", "amd", ...); empty for amg_cg.
  std::string ordering;

  /// One line for logs, e.g. `cholmod (metis): ok, residual 2.2e-15 after 0 refinement
  /// steps; analyse 1.03 s, factorise 0.93 s, solve 0.0212 s, factor 66.0 MB`; a failure adds
  /// its message in parentheses after the code.
  std::string summary() const;
};

/// A sparse SPD solver for one sparsity pattern (create one per mesh).
///
/// Whatever is wrong with the matrix or the vectors is reported through a Status. Only
/// failures that are not about the input (out of memory, integer overflow inside CHOLMOD, MPI
/// that cannot start) throw RunError.
///
/// Not thread-safe: call one object from one thread at a time. Objects of the AMG backend
/// share hypre's process-wide state, so do not run two of them concurrently either; and do not
/// keep one in static storage (hypre and MPI are finalised at exit).
class SpdSolver {
 public:
  virtual ~SpdSolver() = default;
  SpdSolver(const SpdSolver&) = delete;
  SpdSolver& operator=(const SpdSolver&) = delete;

  /// Makes the backend `params.kind` names, or for `automatic` the one its rule picks for
  /// `n_unknowns` (>= 0, the size of the systems this object will solve; used for nothing
  /// else). Throws InputError when `params` is invalid or `n_unknowns` < 0.
  static std::unique_ptr<SpdSolver> create(const SolverParams& params, std::int64_t n_unknowns);

  /// The backend `automatic` picks for `n_unknowns`: cholmod when
  /// `n_unknowns <= params.direct_max_unknowns`, amg_cg otherwise. Other kinds map to
  /// themselves.
  static SolverKind choose_kind(const SolverParams& params, std::int64_t n_unknowns);

  /// Pattern-only step: checks the structure (square, compressed, both triangles present) and
  /// computes the fill-reducing ordering and symbolic factorisation (cholmod) or nothing more
  /// (amg_cg). Values are not read. Discards any previous factorisation.
  virtual Status analyse(const SparseMatrix& A) = 0;

  /// Numeric step for a matrix with the pattern given to analyse(): Cholesky factorisation
  /// (cholmod) or BoomerAMG setup (amg_cg). `singular`, naming a column, when a diagonal entry
  /// is not positive, when the factorisation breaks down (not positive definite), or when its
  /// smallest pivot is round-off (reciprocal_condition < 10 n eps: numerically singular, e.g. a
  /// cluster without imposed pressure); `invalid_input` for NaN/Inf values or another pattern.
  virtual Status factorise(const SparseMatrix& A) = 0;

  /// Solves A x = b with the last successful factorisation. `x` is the initial guess of the
  /// iterative backend when it already has b's size (warm start), otherwise it starts from 0;
  /// the direct backend ignores its content. On return `x` holds the solution (or the last
  /// iterate with `not_converged`). `invalid_input` when b, or an initial guess the backend
  /// uses, holds NaN/Inf. `not_converged`, with the residual reached, when CG misses the
  /// tolerance within max_iterations or breaks down (AMG-CG cannot tell a singular or
  /// indefinite matrix from a hard one; the direct backend can), or when the direct solve
  /// misses it after the refinement steps.
  virtual Status solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) = 0;

  /// analyse(A) then factorise(A); the first failure is returned.
  Status compute(const SparseMatrix& A);

  /// Outcome and timings of the most recent calls.
  virtual const SolveReport& report() const = 0;

 protected:
  SpdSolver() = default;
};

}  // namespace p2f::linalg
