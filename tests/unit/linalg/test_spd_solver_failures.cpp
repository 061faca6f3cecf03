// Degenerate inputs first (docs/code_map.md "Conventions"): every failure is a Status, never an abort or
// an exception.

#include "linalg/model_problems.hpp"
#include "linalg/spd_solver.hpp"
#include "linalg_test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

using namespace p2f;
using namespace p2f::linalg;
using test::make_solver;
using test::random_vector;

namespace {

const SolverKind both_kinds[] = {SolverKind::cholmod, SolverKind::amg_cg};

/// A without row and column k (left with neither entries nor diagonal).
SparseMatrix without_row(const SparseMatrix& A, int k) {
  SparseMatrix B = A;
  B.prune([k](int row, int col, double) { return row != k && col != k; });
  B.makeCompressed();
  return B;
}

/// Factorises A and then (if that worked) solves with b; returns the first failure.
Status factorise_then_solve(SpdSolver& solver, const SparseMatrix& A, const Eigen::VectorXd& b) {
  Status s;
  REQUIRE_NOTHROW(s = solver.compute(A));
  if (!s.ok()) return s;
  Eigen::VectorXd x;
  REQUIRE_NOTHROW(s = solver.solve(b, x));
  return s;
}

}  // namespace

TEST_CASE("linalg: a graph Laplacian without Dirichlet nodes is reported singular", "[linalg]") {
  RandomGraphParams p;
  p.n_nodes = 1000;
  p.n_dirichlet_nodes = 0;
  const Eigen::VectorXd b = random_vector(p.n_nodes, 2);  // not in the range of A
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    p.seed = seed;
    const SparseMatrix A = random_graph_laplacian(p);
    auto direct = make_solver(SolverKind::cholmod, A.rows());
    const Status s = factorise_then_solve(*direct, A, b);
    INFO(s.message);
    CHECK(s.code == StatusCode::singular);
    CHECK_THAT(s.message, Catch::Contains("column"));

    auto amg = make_solver(SolverKind::amg_cg, A.rows());
    const Status t = factorise_then_solve(*amg, A, b);
    INFO(t.message);
    CHECK(t.code == StatusCode::not_converged);
  }
}

TEST_CASE("linalg: an empty row is reported singular naming the row", "[linalg]") {
  const SparseMatrix A = without_row(grid_laplacian(6, 6, 6), 17);
  for (const SolverKind kind : both_kinds) {
    INFO(test::name(kind));
    auto solver = make_solver(kind, A.rows());
    const Status s = factorise_then_solve(*solver, A, Eigen::VectorXd::Ones(A.rows()));
    CHECK(s.code == StatusCode::singular);
    CHECK_THAT(s.message, Catch::Contains("A(17, 17) = 0"));
  }
}

TEST_CASE("linalg: an indefinite matrix fails clearly", "[linalg]") {
  // 6 I - adjacency has eigenvalues in (0, 12); minus 3 I puts some below 0 while every
  // diagonal entry stays positive (3), so only the factorisation or CG can see it.
  SparseMatrix A = grid_laplacian(8, 8, 8);
  for (int i = 0; i < A.rows(); ++i) A.coeffRef(i, i) -= 3.0;
  const Eigen::VectorXd b = random_vector(A.rows(), 4);
  auto direct = make_solver(SolverKind::cholmod, A.rows());
  const Status s = factorise_then_solve(*direct, A, b);
  CHECK(s.code == StatusCode::singular);
  CHECK_THAT(s.message, Catch::Contains("not positive definite"));

  auto amg = make_solver(SolverKind::amg_cg, A.rows());
  const Status t = factorise_then_solve(*amg, A, b);
  INFO(t.message);
  CHECK_FALSE(t.ok());
  CHECK_FALSE(t.message.empty());
}

TEST_CASE("linalg: NaN or Inf in the matrix, b or the initial guess is invalid input",
          "[linalg]") {
  const SparseMatrix A = grid_laplacian(4, 4, 4);
  SparseMatrix bad = A;
  bad.valuePtr()[5] = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd b = Eigen::VectorXd::Ones(A.rows());
  for (const SolverKind kind : both_kinds) {
    INFO(test::name(kind));
    auto solver = make_solver(kind, A.rows());
    REQUIRE(solver->analyse(bad).ok());  // the analysis reads the pattern only
    CHECK(solver->factorise(bad).code == StatusCode::invalid_input);
    REQUIRE(solver->factorise(A).ok());
    Eigen::VectorXd x;
    b[3] = std::numeric_limits<double>::infinity();
    CHECK(solver->solve(b, x).code == StatusCode::invalid_input);
    CHECK_THAT(solver->report().status.message, Catch::Contains("b[3]"));
    b[3] = 1.0;
  }
  auto amg = make_solver(SolverKind::amg_cg, A.rows());
  REQUIRE(amg->compute(A).ok());
  Eigen::VectorXd guess = Eigen::VectorXd::Zero(A.rows());
  guess[0] = std::numeric_limits<double>::quiet_NaN();
  CHECK(amg->solve(b, guess).code == StatusCode::invalid_input);
}

TEST_CASE("linalg: malformed matrices are refused by analyse", "[linalg]") {
  const SparseMatrix A = grid_laplacian(3, 3, 3);
  const SparseMatrix lower = A.triangularView<Eigen::Lower>();
  SparseMatrix rectangular(4, 5);
  rectangular.insert(0, 0) = 1.0;
  rectangular.makeCompressed();
  SparseMatrix uncompressed = A;
  uncompressed.coeffRef(1, 1) += 1.0;
  uncompressed.insert(0, 26) = -1e-3;  // leaves the matrix in uncompressed mode
  for (const SolverKind kind : both_kinds) {
    INFO(test::name(kind));
    auto solver = make_solver(kind, A.rows());
    Status s = solver->analyse(lower);
    CHECK(s.code == StatusCode::invalid_input);
    CHECK_THAT(s.message, Catch::Contains("both triangles"));
    CHECK(solver->analyse(rectangular).code == StatusCode::invalid_input);
    CHECK(solver->analyse(uncompressed).code == StatusCode::invalid_input);
    CHECK(solver->analyse(SparseMatrix(0, 0)).code == StatusCode::invalid_input);
  }
}

TEST_CASE("linalg: calls out of order are invalid input and a failure can be recovered from",
          "[linalg]") {
  const SparseMatrix A = grid_laplacian(4, 4, 4);
  const SparseMatrix empty_row = without_row(A, 0);
  for (const SolverKind kind : both_kinds) {
    INFO(test::name(kind));
    auto solver = make_solver(kind, A.rows());
    Eigen::VectorXd x;
    const Eigen::VectorXd b = Eigen::VectorXd::Ones(A.rows());
    CHECK(solver->factorise(A).code == StatusCode::invalid_input);
    CHECK(solver->solve(b, x).code == StatusCode::invalid_input);
    REQUIRE(solver->compute(A).ok());
    CHECK(solver->solve(Eigen::VectorXd::Ones(3), x).code == StatusCode::invalid_input);

    REQUIRE(solver->analyse(empty_row).ok());
    CHECK(solver->factorise(empty_row).code == StatusCode::singular);
    CHECK(solver->solve(b, x).code == StatusCode::invalid_input);  // no valid factorisation
    REQUIRE(solver->compute(A).ok());
    CHECK(solver->solve(b, x).ok());
  }
}

TEST_CASE("linalg: AMG-CG out of iterations reports not_converged with the residual reached",
          "[linalg]") {
  const PfvLikeSystem system = pfv_like_system({.n_points = 6000, .seed = 3});
  SolverParams params;
  params.kind = SolverKind::amg_cg;
  params.max_iterations = 2;
  auto solver = SpdSolver::create(params, system.matrix.rows());
  REQUIRE(solver->compute(system.matrix).ok());
  Eigen::VectorXd x;
  const Status s = solver->solve(system.rhs, x);
  CHECK(s.code == StatusCode::not_converged);
  CHECK_THAT(s.message, Catch::Contains("relative residual"));
  CHECK(solver->report().iterations == 2);
  CHECK(solver->report().relative_residual > 1e-10);
  CHECK(solver->report().relative_residual < 1.0);  // the iterate is still an improvement
  CHECK(x.allFinite());
}

TEST_CASE("linalg: invalid parameters are refused with the key and the rule", "[linalg]") {
  SolverParams p;
  CHECK_NOTHROW(p.validate());
  p.relative_tolerance = 0.0;
  CHECK_THROWS_WITH(p.validate(), "linear_solver.relative_tolerance = 0 (must be in (0, 1))");
  p = {};
  p.max_iterations = 0;
  CHECK_THROWS_AS(p.validate(), InputError);
  p = {};
  p.threads = -1;
  CHECK_THROWS_AS(SpdSolver::create(p, 10), InputError);
  CHECK_THROWS_AS(SpdSolver::create(SolverParams{}, -1), InputError);
  CHECK(solver_kind_from_string("amg_cg") == SolverKind::amg_cg);
  CHECK_THROWS_WITH(solver_kind_from_string("lu"),
                    "linear_solver.kind = lu (must be one of automatic, cholmod, amg_cg)");
}

TEST_CASE("linalg: a direct solve below an unreachable tolerance is accepted with its residual",
          "[linalg]") {
  const SparseMatrix A = grid_laplacian(8, 8, 8);
  SolverParams p;
  p.kind = SolverKind::cholmod;
  p.relative_tolerance = 1e-18;  // below round-off: refinement stalls before it
  auto solver = SpdSolver::create(p, A.rows());
  const Status s = factorise_then_solve(*solver, A, Eigen::VectorXd::Ones(A.rows()));
  INFO(s.message);
  CHECK(s.ok());
  CHECK(solver->report().relative_residual < 1e-12);
}

TEST_CASE("linalg: a row that is small but independent is not mistaken for a singular one", "[linalg]") {
  // A path of 60 pores, pressure imposed at both ends (identity rows), unit conductances except
  // pore 30, whose two throats conduct 1e-14: its row is 14 decades below the others, which
  // the (min L_jj / max L_jj)^2 estimate once reported as numerically singular. The exact
  // solution is linear in each part; pore 30's pressure is the mean of its neighbours'.
  const int n = 60;
  std::vector<Eigen::Triplet<double>> t;
  auto conductance = [](int i) { return (i == 29 || i == 30) ? 1e-14 : 1.0; };  // throat i: i -- i+1
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  t.emplace_back(0, 0, 1.0);
  t.emplace_back(n - 1, n - 1, 1.0);
  b(0) = 1.0;  // p = 1 at pore 0, 0 at pore n-1
  for (int i = 0; i + 1 < n; ++i) {
    const double g = conductance(i);
    for (const auto& [a, c] : {std::pair{i, i + 1}, std::pair{i + 1, i}}) {
      if (a == 0 || a == n - 1) {  // identity row: the known pressure moves to the right side
        continue;
      }
      t.emplace_back(a, a, g);
      if (c == 0 || c == n - 1)
        b(a) += g * (c == 0 ? 1.0 : 0.0);
      else
        t.emplace_back(a, c, -g);
    }
  }
  SparseMatrix A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  auto direct = make_solver(SolverKind::cholmod, n);
  REQUIRE(direct->compute(A).ok());
  Eigen::VectorXd x;
  REQUIRE(direct->solve(b, x).ok());
  // Pores 1..29 sit between p = 1 and pore 30's pressure; the weak throats take all the drop:
  // flux continuity gives p_29 = p_30 + (p_29 - p_31)/2 and p_29 = 1, p_31 = 0 to 1e-14.
  CHECK(x(15) == Approx(1.0).margin(1e-12));
  CHECK(x(30) == Approx(0.5).margin(1e-9));
  CHECK(x(45) == Approx(0.0).margin(1e-12));
  CHECK((A * x - b).norm() <= 1e-14 * b.norm());
}

TEST_CASE("linalg: AMG-CG accepts a solution at round-off when b is small against A x", "[linalg]") {
  // A long chain of pores, pressure 0 imposed at one end (identity row), a unit source in every
  // other pore: the pressure grows quadratically along the chain and ||A|| ||x|| / ||b|| is
  // ~n^2 = 1e9, so the true residual of any floating-point x is ~1e9 eps ||b|| > 1e-10 ||b||.
  // CG's true residual stalls there; that is the best any solver can do in double precision
  // and must not be reported as a failure (a coupled run stopped on it).
  const int n = 30000;
  std::vector<Eigen::Triplet<double>> t;
  t.emplace_back(0, 0, 1.0);
  for (int i = 1; i < n; ++i) {
    t.emplace_back(i, i, i + 1 < n ? 2.0 : 1.0);
    if (i > 1) t.emplace_back(i, i - 1, -1.0);
    if (i + 1 < n) t.emplace_back(i, i + 1, -1.0);
  }
  SparseMatrix A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::VectorXd b = Eigen::VectorXd::Ones(n);
  b(0) = 0.0;
  // Exact: the flux through link k (between k-1 and k) is the sources beyond it, n - k.
  Eigen::VectorXd exact(n);
  exact(0) = 0.0;
  for (int i = 1; i < n; ++i) exact(i) = exact(i - 1) + static_cast<double>(n - i);
  auto amg = make_solver(SolverKind::amg_cg, n);
  REQUIRE(amg->compute(A).ok());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  const Status s = amg->solve(b, x);
  const double relative = (b - A * x).norm() / b.norm();
  const double backward = (b - A * x).norm() / (4 * x.norm() + b.norm());
  INFO(s.message << "; relative residual " << relative << ", backward error " << backward);
  CHECK(s.ok());
  CHECK(relative > 1e-10);  // the tolerance is out of reach: the case this test is about
  CHECK(backward < 1e-12);
  CHECK((x - exact).lpNorm<Eigen::Infinity>() < 1e-6 * exact.lpNorm<Eigen::Infinity>());
}
