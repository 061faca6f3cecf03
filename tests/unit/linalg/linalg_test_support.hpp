#pragma once
/// \file Helpers shared by the linalg tests.

#include "linalg/spd_solver.hpp"

#include <catch2/catch.hpp>

#include <memory>
#include <random>

namespace p2f::linalg::test {

/// ||b - A x||_2 / ||b||_2, computed here independently of the solvers.
inline double relative_residual(const SparseMatrix& A, const Eigen::VectorXd& b,
                                const Eigen::VectorXd& x) {
  return (b - A * x).norm() / b.norm();
}

/// Reproducible vector with entries uniform in [-1, 1].
inline Eigen::VectorXd random_vector(Eigen::Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

/// A solver of the given kind (never automatic) for an n x n matrix.
inline std::unique_ptr<SpdSolver> make_solver(SolverKind kind, Eigen::Index n,
                                              double tolerance = 1e-10) {
  SolverParams params;
  params.kind = kind;
  params.relative_tolerance = tolerance;
  auto solver = SpdSolver::create(params, n);
  REQUIRE(solver->report().used == kind);
  return solver;
}

/// "cholmod" or "amg_cg", for SECTION / INFO labels.
inline std::string name(SolverKind kind) { return std::string(to_string(kind)); }

}  // namespace p2f::linalg::test
