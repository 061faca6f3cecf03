// Accuracy, factor reuse, warm start and backend choice of linalg/spd_solver.hpp.

#include "linalg/backend_info.hpp"
#include "linalg/model_problems.hpp"
#include "linalg/spd_solver.hpp"
#include "linalg_test_support.hpp"

#include <catch2/catch.hpp>
#include <omp.h>

#include <cmath>
#include <numbers>

using namespace p2f;
using namespace p2f::linalg;
using test::make_solver;
using test::random_vector;
using test::relative_residual;

namespace {

const SolverKind both_kinds[] = {SolverKind::cholmod, SolverKind::amg_cg};

/// Solves A x = b with a fresh solver of `kind`; requires success.
Eigen::VectorXd solve_with(SolverKind kind, const SparseMatrix& A, const Eigen::VectorXd& b,
                           double tolerance = 1e-10) {
  auto solver = make_solver(kind, A.rows(), tolerance);
  REQUIRE(solver->compute(A).ok());
  Eigen::VectorXd x;
  const Status s = solver->solve(b, x);
  INFO(solver->report().summary());
  REQUIRE(s.ok());
  CHECK(solver->report().relative_residual <= tolerance);
  CHECK(relative_residual(A, b, x) <= tolerance);
  return x;
}

}  // namespace

TEST_CASE("linalg: both backends recover a known solution of a 7-point grid Laplacian",
          "[linalg]") {
  const int m = 16;
  const SparseMatrix A = grid_laplacian(m, m, m);
  const Eigen::VectorXd exact = random_vector(A.rows(), 7);
  const Eigen::VectorXd b = A * exact;
  // Eigenvalues of the Dirichlet 7-point operator: sum over 3 axes of 2 - 2 cos(k pi/(m+1)),
  // so cond_2 = (1 + cos t) / (1 - cos t) with t = pi / (m + 1) (about 116). The forward
  // error is bounded by cond_2 times the relative residual.
  const double t = std::numbers::pi / (m + 1);
  const double condition = (1 + std::cos(t)) / (1 - std::cos(t));
  for (const SolverKind kind : both_kinds) {
    INFO(test::name(kind));
    const Eigen::VectorXd x = solve_with(kind, A, b);
    const double error = (x - exact).norm() / exact.norm();
    CHECK(error <= condition * relative_residual(A, b, x) + 1e-14);
    CHECK(error <= 1e-8);
  }
}

TEST_CASE("linalg: both backends agree on a random graph Laplacian with a few Dirichlet nodes",
          "[linalg]") {
  RandomGraphParams p;
  p.n_nodes = 1500;
  p.n_dirichlet_nodes = 5;
  const SparseMatrix A = random_graph_laplacian(p);
  const Eigen::VectorXd b = random_vector(A.rows(), 3);
  const Eigen::VectorXd direct = solve_with(SolverKind::cholmod, A, b);
  const Eigen::VectorXd amg = solve_with(SolverKind::amg_cg, A, b);
  CHECK((direct - amg).norm() / direct.norm() <= 1e-8);
}

TEST_CASE("linalg: both backends agree on a PFV-shaped system and respect the maximum principle",
          "[linalg]") {
  const PfvLikeSystem system = pfv_like_system({.n_points = 8000, .seed = 5});
  const Eigen::VectorXd direct = solve_with(SolverKind::cholmod, system.matrix, system.rhs);
  const Eigen::VectorXd amg = solve_with(SolverKind::amg_cg, system.matrix, system.rhs);
  CHECK((direct - amg).norm() / direct.norm() <= 1e-8);
  // An M-matrix with Dirichlet pressures 0 and 1 gives pressures in [0, 1].
  CHECK(direct.minCoeff() >= -1e-12);
  CHECK(direct.maxCoeff() <= 1 + 1e-12);
}

TEST_CASE("linalg: one analysis serves two factorisations and several right-hand sides",
          "[linalg]") {
  RandomGraphParams p;
  p.n_nodes = 800;
  const SparseMatrix A1 = random_graph_laplacian(p);
  SparseMatrix A2 = 2.0 * A1;  // same pattern, other values
  for (int i = 0; i < A2.rows(); ++i) A2.coeffRef(i, i) += 0.5 + 0.001 * i;
  for (const SolverKind kind : both_kinds) {
    INFO(test::name(kind));
    auto solver = make_solver(kind, A1.rows());
    REQUIRE(solver->analyse(A1).ok());
    for (const SparseMatrix* A : {&A1, static_cast<const SparseMatrix*>(&A2)}) {
      REQUIRE(solver->factorise(*A).ok());
      for (unsigned seed = 1; seed <= 3; ++seed) {
        const Eigen::VectorXd b = random_vector(A1.rows(), seed);
        Eigen::VectorXd x;
        REQUIRE(solver->solve(b, x).ok());
        CHECK(relative_residual(*A, b, x) <= 1e-10);
      }
    }
  }
}

TEST_CASE("linalg: a new pattern is refused by factorise and accepted after analyse",
          "[linalg]") {
  const SparseMatrix A = grid_laplacian(6, 6, 6);
  SparseMatrix B = A;
  B.coeffRef(0, 100) = -0.5;  // one more symmetric pair of entries
  B.coeffRef(100, 0) = -0.5;
  B.makeCompressed();
  for (const SolverKind kind : both_kinds) {
    INFO(test::name(kind));
    auto solver = make_solver(kind, A.rows());
    REQUIRE(solver->compute(A).ok());
    const Status s = solver->factorise(B);
    CHECK(s.code == StatusCode::invalid_input);
    CHECK_THAT(s.message, Catch::Contains("analyse()"));
    REQUIRE(solver->compute(B).ok());
    Eigen::VectorXd x;
    const Eigen::VectorXd b = Eigen::VectorXd::Ones(B.rows());
    REQUIRE(solver->solve(b, x).ok());
    CHECK(relative_residual(B, b, x) <= 1e-10);
  }
}

TEST_CASE("linalg: AMG-CG started from the exact solution needs at most one iteration",
          "[linalg]") {
  const PfvLikeSystem system = pfv_like_system({.n_points = 6000, .seed = 2});
  const SparseMatrix& A = system.matrix;
  const Eigen::VectorXd exact = random_vector(A.rows(), 11);
  const Eigen::VectorXd b = A * exact;
  auto solver = make_solver(SolverKind::amg_cg, A.rows());
  REQUIRE(solver->compute(A).ok());

  Eigen::VectorXd cold;
  REQUIRE(solver->solve(b, cold).ok());
  const int cold_iterations = solver->report().iterations;
  CHECK(cold_iterations > 1);

  Eigen::VectorXd x = exact;
  REQUIRE(solver->solve(b, x).ok());
  CHECK(solver->report().iterations <= 1);
  CHECK((x - exact).norm() <= 1e-10 * exact.norm());

  x = cold;  // the previous solution: already converged
  REQUIRE(solver->solve(b, x).ok());
  CHECK(solver->report().iterations <= 1);

  x = exact + 1e-6 * random_vector(A.rows(), 12);  // a close guess saves iterations
  REQUIRE(solver->solve(b, x).ok());
  CHECK(solver->report().iterations < cold_iterations);
}

TEST_CASE("linalg: the direct backend ignores the content of x", "[linalg]") {
  const SparseMatrix A = grid_laplacian(5, 5, 5);
  const Eigen::VectorXd b = random_vector(A.rows(), 1);
  auto solver = make_solver(SolverKind::cholmod, A.rows());
  REQUIRE(solver->compute(A).ok());
  Eigen::VectorXd x1, x2 = Eigen::VectorXd::Constant(A.rows(), std::nan(""));
  REQUIRE(solver->solve(b, x1).ok());
  REQUIRE(solver->solve(b, x2).ok());
  CHECK(x1 == x2);
}

TEST_CASE("linalg: a zero right-hand side gives x = 0 without iterating", "[linalg]") {
  const SparseMatrix A = grid_laplacian(4, 4, 4);
  for (const SolverKind kind : both_kinds) {
    auto solver = make_solver(kind, A.rows());
    REQUIRE(solver->compute(A).ok());
    Eigen::VectorXd x = Eigen::VectorXd::Ones(A.rows());
    REQUIRE(solver->solve(Eigen::VectorXd::Zero(A.rows()), x).ok());
    CHECK(x.isZero(0.0));
    CHECK(solver->report().iterations == 0);
  }
}

TEST_CASE("linalg: automatic uses CHOLMOD up to direct_max_unknowns and AMG-CG above",
          "[linalg]") {
  SolverParams params;
  const std::int64_t limit = params.direct_max_unknowns;
  CHECK(limit == default_direct_max_unknowns);
  CHECK(SpdSolver::choose_kind(params, 0) == SolverKind::cholmod);
  CHECK(SpdSolver::choose_kind(params, limit) == SolverKind::cholmod);
  CHECK(SpdSolver::choose_kind(params, limit + 1) == SolverKind::amg_cg);
  params.direct_max_unknowns = 10;
  CHECK(SpdSolver::create(params, 10)->report().used == SolverKind::cholmod);
  CHECK(SpdSolver::create(params, 11)->report().used == SolverKind::amg_cg);
  params.kind = SolverKind::cholmod;
  CHECK(SpdSolver::create(params, 1'000'000'000)->report().used == SolverKind::cholmod);
  params.kind = SolverKind::amg_cg;
  CHECK(SpdSolver::create(params, 1)->report().used == SolverKind::amg_cg);
}

TEST_CASE("linalg: CHOLMOD uses METIS and reports its factor", "[linalg]") {
  const SparseMatrix A = grid_laplacian(12, 12, 12);
  auto solver = make_solver(SolverKind::cholmod, A.rows());
  REQUIRE(solver->compute(A).ok());
  const SolveReport& r = solver->report();
  CHECK(r.ordering == "metis");
  CHECK(r.factor_nonzeros >= A.nonZeros() / 2);
  CHECK(r.factor_bytes >= static_cast<long long>(8 * r.factor_nonzeros));
  CHECK(r.reciprocal_condition > 0.01);  // (min/max pivot) of a well-conditioned operator
  Eigen::VectorXd x;
  REQUIRE(solver->solve(Eigen::VectorXd::Ones(A.rows()), x).ok());
  CHECK_THAT(solver->report().summary(), Catch::StartsWith("cholmod (metis): ok, residual"));
}

TEST_CASE("linalg: threads sets the BLAS thread count CHOLMOD runs with", "[linalg]") {
  const int before = backend_info().blas_threads;
  const SparseMatrix A = grid_laplacian(4, 4, 4);
  for (const int threads : {1, before}) {
    SolverParams params;
    params.kind = SolverKind::cholmod;
    params.threads = threads;
    auto solver = SpdSolver::create(params, A.rows());
    REQUIRE(solver->compute(A).ok());
    CHECK(backend_info().blas_threads == threads);
  }
}

TEST_CASE("linalg: the supernodal back-substitution is accurate without refinement", "[linalg]") {
  // A 24^3 grid Laplacian (13 824 unknowns) has supernodes of many sizes; the plain forward and
  // backward sweeps must reach round-off on their own (refinement would hide a sweep that is
  // only roughly right): relative residual <= 1e-14 with 0 refinement steps.
  const SparseMatrix A = grid_laplacian(24, 24, 24);
  const Eigen::VectorXd exact = random_vector(A.rows(), 11);
  const Eigen::VectorXd b = A * exact;
  SolverParams p;
  p.kind = SolverKind::cholmod;
  p.max_refinement_steps = 0;
  p.relative_tolerance = 1e-14;
  auto solver = SpdSolver::create(p, A.rows());
  REQUIRE(solver->compute(A).ok());
  Eigen::VectorXd x;
  REQUIRE(solver->solve(b, x).ok());
  CHECK(solver->report().iterations == 0);
  CHECK(relative_residual(A, b, x) <= 1e-14);
  CHECK((x - exact).norm() / exact.norm() <= 1e-12);
  // Several right-hand sides with the same factor (the coupled steps' pattern).
  for (int seed = 1; seed <= 3; ++seed) {
    const Eigen::VectorXd y = random_vector(A.rows(), 100 + seed);
    REQUIRE(solver->solve(A * y, x).ok());
    CHECK((x - y).norm() / y.norm() <= 1e-12);
  }
}

TEST_CASE("linalg: a backward-stable direct solve is not refined", "[linalg]") {
  // Below a normwise backward error of 4 eps refinement in the same precision cannot help, so
  // even an unreachable tolerance costs no extra solve (the coupled steps' right-hand sides,
  // small against A x, would otherwise pay two more solves each).
  const SparseMatrix A = grid_laplacian(20, 20, 20);
  const Eigen::VectorXd b = A * random_vector(A.rows(), 5);
  SolverParams p;
  p.kind = SolverKind::cholmod;
  p.relative_tolerance = 1e-17;  // unreachable
  auto solver = SpdSolver::create(p, A.rows());
  REQUIRE(solver->compute(A).ok());
  Eigen::VectorXd x;
  const Status s = solver->solve(b, x);
  INFO(solver->report().summary());
  REQUIRE(s.ok());  // accepted: below 1e-8 (documented)
  CHECK(solver->report().iterations == 0);
  CHECK(relative_residual(A, b, x) <= 1e-14);
}

TEST_CASE("linalg: a factor's later solves skip the residual once its first was backward stable",
          "[linalg]") {
  // The residual (a product with A) is recomputed for the first solve of each factorisation
  // only, when that one is backward stable to 4 eps (the sweeps' backward error is bounded by
  // the factor, not by b); the later solves report NaN, and are as accurate.
  const SparseMatrix A = grid_laplacian(16, 16, 16);
  SolverParams p;
  p.kind = SolverKind::cholmod;
  auto solver = SpdSolver::create(p, A.rows());
  Eigen::VectorXd x;
  for (int factorisation = 0; factorisation < 2; ++factorisation) {
    REQUIRE(solver->compute(A).ok());
    for (int seed = 1; seed <= 3; ++seed) {
      const Eigen::VectorXd y = random_vector(A.rows(), 40 + seed);
      const Eigen::VectorXd b = A * y;
      REQUIRE(solver->solve(b, x).ok());
      INFO("factorisation " << factorisation << ", solve " << seed << ": " << solver->report().summary());
      if (seed == 1) {
        CHECK(solver->report().relative_residual <= 1e-14);
        CHECK_THAT(solver->report().summary(), Catch::Contains("residual") && !Catch::Contains("not recomputed"));
      } else {
        CHECK(std::isnan(solver->report().relative_residual));
        CHECK_THAT(solver->report().summary(), Catch::Contains("residual not recomputed"));
      }
      CHECK(relative_residual(A, b, x) <= 1e-14);
      CHECK((x - y).norm() / y.norm() <= 1e-12);
    }
  }
}

TEST_CASE("linalg: a solve inside a two-thread team splits the sweeps and gives the same bits",
          "[linalg]") {
  // The sweeps of a large enough factor run the two halves of its elimination tree as OpenMP
  // tasks (supernodal_sweeps.hpp, SweepPlan). Called from a `single` block of a two-thread team,
  // they may run on either thread; called outside, in sequence. Either way the same operations
  // in the same order: the solutions are compared for equality, not within a tolerance.
  PfvLikeParams pp;
  pp.n_points = 6000;  // about the oedometer case's 5 600 cells
  const PfvLikeSystem sys = pfv_like_system(pp);
  SolverParams p;
  p.kind = SolverKind::cholmod;
  auto solver = SpdSolver::create(p, sys.matrix.rows());
  REQUIRE(solver->compute(sys.matrix).ok());
  Eigen::VectorXd serial;
  REQUIRE(solver->solve(sys.rhs, serial).ok());
  CHECK(relative_residual(sys.matrix, sys.rhs, serial) <= 1e-14);
  for (int round = 0; round < 20; ++round) {
    Eigen::VectorXd teamed;
    bool ok = false;
    int team = 0;
#pragma omp parallel num_threads(2)
#pragma omp single
    {
      team = omp_get_num_threads();
      ok = solver->solve(sys.rhs, teamed).ok();
    }
    REQUIRE(ok);
    CHECK(team == 2);
    REQUIRE(teamed.size() == serial.size());
    CHECK((teamed.array() == serial.array()).all());
  }
}
