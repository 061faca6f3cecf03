/// \file Direct backend: CHOLMOD supernodal Cholesky A = L L' (Chen, Davis, Hager, Rajamanickam,
/// ACM TOMS 35(3) 2008) with a METIS nested-dissection ordering, BLAS-3 kernels from OpenBLAS.
///
/// Why the 64-bit (`cholmod_l_*`) interface although Eigen's indices are `int`: for 3-D
/// problems nnz(L) grows like n^(4/3) and passes 2^31 entries near 2-3 million unknowns, where
/// the `int` interface fails with CHOLMOD_TOO_LARGE. The lower triangle is copied once per
/// analyse (indices) and per factorise (values), O(nnz(A)), negligible beside the factorisation;
/// the copy also serves the residual checks of solve().
///
/// Back-substitution: our own supernodal forward and backward sweeps over CHOLMOD's factor
/// (supernodal_sweeps.hpp) instead of cholmod_solve2, whose BLAS calls per supernode (dtrsv,
/// dgemv, each taking OpenBLAS's buffer lock) cost more than the arithmetic on the small
/// supernodes of pore meshes: measured 3 x faster on 5 700 unknowns. Same operations in the
/// same order for a given factor, so deterministic; tested against cholmod_solve2 to round-off.

#include "core/error.hpp"
#include "linalg/detail/backends.hpp"
#include "linalg/detail/blas.hpp"
#include "linalg/detail/solver_base.hpp"
#include "linalg/detail/supernodal_sweeps.hpp"

#include <Eigen/Core>
#include <cholmod.h>
#include <fmt/format.h>

#include <cstdint>
#include <limits>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

namespace p2f::linalg::detail {
namespace {

using Long = SuiteSparse_long;
static_assert(std::is_same_v<Long, std::int64_t>, "SupernodalFactor views CHOLMOD's index arrays as std::int64_t");

/// cholmod_common, started and finished with the object.
struct Common {
  cholmod_common c{};
  Common() {
    cholmod_l_start(&c);
    c.print = 0;                           // CHOLMOD prints nothing; statuses are mapped below
    c.nmethods = 1;                        // one ordering, no search:
    c.method[0].ordering = CHOLMOD_METIS;  // METIS_NodeND nested dissection
    c.postorder = 1;                       // weighted postorder of the elimination tree
    c.supernodal = CHOLMOD_SUPERNODAL;     // always supernodal (BLAS-3) LL'
    c.final_ll = 1;
    c.quick_return_if_not_posdef = 1;
  }
  ~Common() { cholmod_l_finish(&c); }
  Common(const Common&) = delete;
  Common& operator=(const Common&) = delete;
};

struct FactorDeleter {
  cholmod_common* common;
  void operator()(cholmod_factor* factor) const { cholmod_l_free_factor(&factor, common); }
};
using FactorPtr = std::unique_ptr<cholmod_factor, FactorDeleter>;

/// Dense work vectors cholmod_l_solve2 allocates on first use and reuses afterwards.
struct SolveWorkspace {
  cholmod_common* common;
  cholmod_dense* x = nullptr;
  cholmod_dense* y = nullptr;
  cholmod_dense* e = nullptr;
  explicit SolveWorkspace(cholmod_common* c) : common(c) {}
  ~SolveWorkspace() {
    cholmod_l_free_dense(&x, common);
    cholmod_l_free_dense(&y, common);
    cholmod_l_free_dense(&e, common);
  }
  SolveWorkspace(const SolveWorkspace&) = delete;
  SolveWorkspace& operator=(const SolveWorkspace&) = delete;
};

std::string_view status_name(int status) {
  switch (status) {
    case CHOLMOD_NOT_INSTALLED: return "method not installed";
    case CHOLMOD_OUT_OF_MEMORY: return "out of memory";
    case CHOLMOD_TOO_LARGE: return "integer overflow (problem too large)";
    case CHOLMOD_INVALID: return "invalid input";
    case CHOLMOD_GPU_PROBLEM: return "GPU failure";
    case CHOLMOD_NOT_POSDEF: return "matrix not positive definite";
    case CHOLMOD_DSMALL: return "tiny diagonal entry";
  }
  return "unknown status";
}

std::string_view ordering_name(int ordering) {
  switch (ordering) {
    case CHOLMOD_NATURAL: return "natural";
    case CHOLMOD_GIVEN: return "given";
    case CHOLMOD_AMD: return "amd";
    case CHOLMOD_METIS: return "metis";
    case CHOLMOD_NESDIS: return "nesdis";
    case CHOLMOD_COLAMD: return "colamd";
    case CHOLMOD_POSTORDERED: return "postordered";
  }
  return "unknown";
}

/// CHOLMOD failures that are not a property of the matrix (memory, size, installation) stop
/// the run: docs/code_map.md "Conventions" (RunError).
[[noreturn]] void throw_cholmod_error(const char* call, int status, Long n) {
  throw RunError(fmt::format("linalg: CHOLMOD {} failed for {} unknowns: {} (status {})", call,
                             n, status_name(status), status));
}

/// y = A x for the symmetric A whose lower triangle (with diagonal) is stored column-wise.
void symmetric_lower_multiply(const std::vector<Long>& col_ptr, const std::vector<Long>& row,
                              const std::vector<double>& value, const Eigen::VectorXd& x,
                              Eigen::VectorXd& y) {
  y.setZero(x.size());
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    double yj = 0.0;
    for (Long p = col_ptr[j]; p < col_ptr[j + 1]; ++p) {
      const Long i = row[p];
      y[i] += value[p] * x[j];
      if (i != j) yj += value[p] * x[i];
    }
    y[j] += yj;
  }
}

/// Column (original numbering) of the smallest diagonal entry of a supernodal factor L.
/// The smallest pivot relative to its own diagonal entry, L_jj^2 / A_jj, and its column (in
/// the matrix's numbering). This is the pivot of the diagonally scaled matrix
/// D^-1/2 A D^-1/2 (whose factor is D^-1/2 L): 1 for a row independent of the rows eliminated
/// before it, ~n eps for a numerically dependent one. Unlike CHOLMOD's rcond estimate
/// (min L_jj / max L_jj)^2 it does not mistake a row that is merely small (a pore whose throats
/// are all narrow) for a singular one. Supernodal LL' factors only.
std::pair<double, Long> smallest_relative_pivot(const cholmod_factor& L, const std::vector<double>& diagonal) {
  const auto* super = static_cast<const Long*>(L.super);
  const auto* pi = static_cast<const Long*>(L.pi);
  const auto* px = static_cast<const Long*>(L.px);
  const auto* x = static_cast<const double*>(L.x);
  const auto* perm = static_cast<const Long*>(L.Perm);
  Long best = 0;
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < L.nsuper; ++s) {
    const Long rows = pi[s + 1] - pi[s];  // column j of supernode s: L(j, j) at px + j * (rows + 1)
    for (Long j = 0; j < super[s + 1] - super[s]; ++j) {
      const double pivot = x[px[s] + j * (rows + 1)];
      const double a = diagonal[static_cast<std::size_t>(perm[super[s] + j])];
      const double relative = a > 0 ? pivot * pivot / a : 0.0;
      if (relative < smallest) smallest = relative, best = super[s] + j;
    }
  }
  return {smallest, perm[best]};
}

/// Below this relative pivot the pivot is within a few times the backward error of Cholesky
/// (~ n eps, Higham 2002 Thm 10.3, for the scaled matrix): numerically zero. Singular graph
/// Laplacians give about n eps; PFV systems with conductances over 18 decades (the bounds of
/// pfv::PoreGeometry) give >= 1e-3.
double singular_threshold(std::size_t n) {
  return 10.0 * static_cast<double>(n) * std::numeric_limits<double>::epsilon();
}

class CholmodSolver final : public SolverBase {
 public:
  explicit CholmodSolver(const SolverParams& params)
      : SolverBase(params, SolverKind::cholmod),
        factor_(nullptr, FactorDeleter{&common_.c}),
        workspace_(&common_.c) {}

 private:
  Status analyse_impl(const SparseMatrix& A) override;
  Status factorise_impl(const SparseMatrix& A) override;
  SolveOutcome solve_impl(const Eigen::VectorXd& b, Eigen::VectorXd& x) override;
  bool uses_initial_guess() const override { return false; }

  cholmod_sparse lower_view();
  void solve_into(const Eigen::VectorXd& b, Eigen::VectorXd& x);
  double relative_residual(const Eigen::VectorXd& b, const Eigen::VectorXd& x);
  long long factor_bytes() const;

  Common common_;  // first member: destroyed last
  FactorPtr factor_;
  SolveWorkspace workspace_;
  std::vector<Long> col_ptr_;    // lower triangle of A, column-wise, with the diagonal
  std::vector<Long> row_index_;
  std::vector<double> values_;
  double matrix_norm_ = 0.0;     // ||A||_1 (= ||A||_inf) of the last factorised matrix
  std::vector<double> diagonal_;  // A's diagonal (the relative-pivot test)
  bool verified_ = false;          // the factor's first solve was backward stable (see solve_impl)
  Eigen::VectorXd residual_;     // work vectors of solve()
  Eigen::VectorXd correction_;
  SupernodalFactor sweep_factor_;  // view of factor_ for our sweeps (set by factorise_impl)
  SweepWorkspace sweeps_;
  bool sweeps_ready_ = false;      // factor_ is supernodal LL' and real: our sweeps apply
};

cholmod_sparse CholmodSolver::lower_view() {
  cholmod_sparse view{};
  view.nrow = view.ncol = col_ptr_.size() - 1;
  view.nzmax = row_index_.size();
  view.p = col_ptr_.data();
  view.i = row_index_.data();
  view.x = values_.data();
  view.stype = -1;  // symmetric, lower triangle stored
  view.itype = CHOLMOD_LONG;
  view.xtype = CHOLMOD_REAL;
  view.dtype = CHOLMOD_DOUBLE;
  view.sorted = 1;
  view.packed = 1;
  return view;
}

Status CholmodSolver::analyse_impl(const SparseMatrix& A) {
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  col_ptr_.assign(1, 0);
  row_index_.clear();
  for (int col = 0; col < A.cols(); ++col) {
    for (int p = outer[col]; p < outer[col + 1]; ++p)
      if (inner[p] >= col) row_index_.push_back(inner[p]);
    col_ptr_.push_back(static_cast<Long>(row_index_.size()));
  }
  values_.assign(row_index_.size(), 0.0);  // the analysis reads the pattern only
  cholmod_sparse view = lower_view();
  factor_.reset(cholmod_l_analyze(&view, &common_.c));
  if (!factor_) throw_cholmod_error("analyze", common_.c.status, A.rows());
  SolveReport& r = report_fields();
  r.ordering = ordering_name(factor_->ordering);
  r.factor_nonzeros = common_.c.lnz;
  r.factor_bytes = 0;
  return Status::success();
}

Status CholmodSolver::factorise_impl(const SparseMatrix& A) {
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* values = A.valuePtr();
  std::size_t k = 0;
  for (int col = 0; col < A.cols(); ++col)
    for (int p = outer[col]; p < outer[col + 1]; ++p)
      if (inner[p] >= col) values_[k++] = values[p];
  matrix_norm_ = 0.0;
  for (int col = 0; col < A.cols(); ++col) {
    double sum = 0.0;
    for (int p = outer[col]; p < outer[col + 1]; ++p) sum += std::abs(values[p]);
    matrix_norm_ = std::max(matrix_norm_, sum);
  }
  set_blas_threads(params().threads);
  verified_ = false;
  sweeps_ready_ = false;
  cholmod_sparse view = lower_view();
  const int ok = cholmod_l_factorize(&view, factor_.get(), &common_.c);
  const int status = common_.c.status;
  report_fields().factor_bytes = factor_bytes();
  report_fields().reciprocal_condition = 0.0;
  if (status == CHOLMOD_NOT_POSDEF) {
    const auto minor = static_cast<Long>(factor_->minor);
    const Long column = static_cast<const Long*>(factor_->Perm)[minor];
    return Status::failure(
        StatusCode::singular,
        fmt::format("linalg: the matrix is not positive definite: the Cholesky factorisation "
                    "broke down at column {} (pivot {} of {} in METIS order); singular (a "
                    "cluster without imposed pressure?) or indefinite",
                    column, minor, A.rows()));
  }
  if (!ok || status < CHOLMOD_OK) throw_cholmod_error("factorize", status, A.rows());
  report_fields().reciprocal_condition = cholmod_l_rcond(factor_.get(), &common_.c);
  diagonal_.resize(static_cast<std::size_t>(A.rows()));
  for (std::size_t col = 0; col + 1 < col_ptr_.size(); ++col) {  // sorted rows: the diagonal comes first
    const auto first = static_cast<std::size_t>(col_ptr_[col]);
    const bool has = first < static_cast<std::size_t>(col_ptr_[col + 1]) && row_index_[first] == static_cast<Long>(col);
    diagonal_[col] = has ? values_[first] : 0.0;
  }
  const auto [pivot, column] = smallest_relative_pivot(*factor_, diagonal_);
  if (pivot < singular_threshold(factor_->n))
    return Status::failure(
        StatusCode::singular,
        fmt::format("linalg: the matrix is numerically singular: the Cholesky pivot at column {} "
                    "is round-off ({:.2g} of its diagonal entry < 10 n eps = {:.2g}); a cluster "
                    "without imposed pressure?",
                    column, pivot, singular_threshold(factor_->n)));
  const cholmod_factor& L = *factor_;
  if (L.is_super && L.is_ll && L.xtype == CHOLMOD_REAL) {
    sweep_factor_ = SupernodalFactor{static_cast<std::int64_t>(L.n), static_cast<std::int64_t>(L.nsuper),
                                     static_cast<const std::int64_t*>(L.Perm), static_cast<const std::int64_t*>(L.super),
                                     static_cast<const std::int64_t*>(L.pi), static_cast<const std::int64_t*>(L.px),
                                     static_cast<const std::int64_t*>(L.s), static_cast<const double*>(L.x)};
    prepare_sweeps(sweep_factor_, sweeps_);
    sweeps_ready_ = true;
  }
  return Status::success();
}

long long CholmodSolver::factor_bytes() const {
  const cholmod_factor& L = *factor_;
  const auto n = static_cast<long long>(L.n);
  if (!L.is_super) return static_cast<long long>(L.nzmax) * (8 + 8) + 5 * n * 8;
  const auto nsuper = static_cast<long long>(L.nsuper);
  // values + row patterns + super/pi/px + Perm and ColCount
  return static_cast<long long>(L.xsize) * 8 + static_cast<long long>(L.ssize) * 8 +
         3 * (nsuper + 1) * 8 + 2 * n * 8;
}

void CholmodSolver::solve_into(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  if (sweeps_ready_) {
    supernodal_solve(sweep_factor_, sweeps_, b, x);
    return;
  }
  cholmod_dense rhs{};
  rhs.nrow = rhs.d = rhs.nzmax = static_cast<std::size_t>(b.size());
  rhs.ncol = 1;
  rhs.x = const_cast<double*>(b.data());  // read only
  rhs.xtype = CHOLMOD_REAL;
  rhs.dtype = CHOLMOD_DOUBLE;
  if (!cholmod_l_solve2(CHOLMOD_A, factor_.get(), &rhs, nullptr, &workspace_.x, nullptr,
                        &workspace_.y, &workspace_.e, &common_.c))
    throw_cholmod_error("solve2", common_.c.status, b.size());
  x = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(workspace_.x->x), b.size());
}

double CholmodSolver::relative_residual(const Eigen::VectorXd& b, const Eigen::VectorXd& x) {
  symmetric_lower_multiply(col_ptr_, row_index_, values_, x, residual_);
  residual_ = b - residual_;
  return residual_.norm() / b.norm();
}

/// Largest residual a direct solve may keep when refinement stalls above the tolerance [-].
constexpr double direct_acceptable_residual = 1e-8;
/// Largest normwise backward error ||b - A x||_inf / (||A||_inf ||x||_inf + ||b||_inf) a direct
/// solve may keep [-]. Cholesky is backward stable (~n eps): a solution this close to an exact
/// one of a nearby system is as accurate as the matrix allows, even when the relative residual
/// is large because b is small against A x (sources whose pressure field is dominated by its
/// smoothest, least damped modes).
constexpr double direct_acceptable_backward_error = 1e-12;
/// Backward error below which refinement is not tried: 4 eps.
constexpr double refinement_floor = 4 * std::numeric_limits<double>::epsilon();

SolveOutcome CholmodSolver::solve_impl(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  set_blas_threads(params().threads);
  solve_into(b, x);
  SolveOutcome out;
  // The sweeps are backward stable with a bound set by the factor, not by b (Higham, Accuracy
  // and Stability of Numerical Algorithms, thm. 10.4): once a solve with this factor is backward
  // stable to round-off, the next ones are too, and their residual (a product with A, 5 % of a
  // coupled step) is not recomputed. The coupled cycle checks each solve's mass balance.
  if (verified_) {
    out.relative_residual = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  out.relative_residual = relative_residual(b, x);
  // Normwise backward error of x (residual_ holds b - A x).
  auto backward_error = [&](const Eigen::VectorXd& sol) {
    return residual_.lpNorm<Eigen::Infinity>() /
           (matrix_norm_ * sol.lpNorm<Eigen::Infinity>() + b.lpNorm<Eigen::Infinity>());
  };
  // Iterative refinement x <- x + A^-1 (b - A x) with the same factor, kept while it helps;
  // not tried when x is already backward stable to a few units of round-off (refinement in the
  // same precision cannot do better, and the coupled right-hand sides, small against A x, would
  // otherwise pay two more solves each: 3 x the cost of a step's solve).
  verified_ = backward_error(x) <= refinement_floor;  // the later solves skip the residual
  while (out.relative_residual > params().relative_tolerance &&
         out.iterations < params().max_refinement_steps && backward_error(x) > refinement_floor) {
    solve_into(residual_, correction_);
    correction_ += x;
    const double refined = relative_residual(b, correction_);
    if (!(refined < out.relative_residual)) break;
    x.swap(correction_);
    out.relative_residual = refined;
    ++out.iterations;
  }
  // A direct solve that refinement cannot improve is as accurate as the matrix allows: below
  // max(tolerance, 1e-8) it is accepted (the residual is reported); above, the factor is
  // unusable and the solve fails.
  if (out.relative_residual <= std::max(params().relative_tolerance, direct_acceptable_residual)) return out;
  relative_residual(b, x);  // residual_ of the kept x (the loop may have left a rejected one's)
  const double backward = backward_error(x);
  if (backward <= direct_acceptable_backward_error) return out;
  out.status = Status::failure(
      StatusCode::not_converged,
      fmt::format("linalg: CHOLMOD reached a relative residual of {:.3g} (> {:.3g}) and a backward "
                  "error of {:.3g} (> {:.3g}) after {} refinement steps; the matrix is too ill-conditioned",
                  out.relative_residual, std::max(params().relative_tolerance, direct_acceptable_residual),
                  backward, direct_acceptable_backward_error, out.iterations));
  return out;
}

}  // namespace

std::unique_ptr<SpdSolver> make_cholmod_solver(const SolverParams& params) {
  return std::make_unique<CholmodSolver>(params);
}

}  // namespace p2f::linalg::detail
