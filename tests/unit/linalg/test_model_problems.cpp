// The model systems of linalg/model_problems.hpp have the structure the solvers' tests rely on.

#include "linalg/model_problems.hpp"

#include <catch2/catch.hpp>

using namespace p2f;
using namespace p2f::linalg;

namespace {

bool is_symmetric(const SparseMatrix& A) {
  const SparseMatrix At = A.transpose();
  return (A - At).norm() == 0.0;
}

/// Row sums of a Laplacian plus Dirichlet terms: >= 0, and > 0 exactly on rows touching a
/// Dirichlet node.
Eigen::VectorXd row_sums(const SparseMatrix& A) { return A * Eigen::VectorXd::Ones(A.cols()); }

}  // namespace

TEST_CASE("linalg: the grid Laplacian has diagonal 6 and -1 per grid neighbour", "[linalg]") {
  const SparseMatrix A = grid_laplacian(3, 4, 5);
  REQUIRE(A.rows() == 60);
  CHECK(A.isCompressed());
  CHECK(is_symmetric(A));
  CHECK(A.diagonal().isConstant(6.0));
  const int centre = 1 + 3 * (1 + 4 * 2);  // (1, 1, 2) has all 6 neighbours inside
  CHECK(row_sums(A)[centre] == 0.0);
  CHECK(row_sums(A)[0] == 3.0);  // a corner: 3 eliminated Dirichlet neighbours
  CHECK(A.nonZeros() == 60 + 2 * (2 * 4 * 5 + 3 * 3 * 5 + 3 * 4 * 4));
}

TEST_CASE("linalg: the random graph Laplacian is singular only without Dirichlet nodes",
          "[linalg]") {
  RandomGraphParams p;
  p.n_nodes = 200;
  p.n_dirichlet_nodes = 0;
  const SparseMatrix L = random_graph_laplacian(p);
  CHECK(is_symmetric(L));
  CHECK(row_sums(L).cwiseAbs().maxCoeff() <= 1e-9 * L.diagonal().maxCoeff());
  p.n_dirichlet_nodes = 4;
  p.dirichlet_weight = 2.0;
  const SparseMatrix A = random_graph_laplacian(p);
  CHECK(A.nonZeros() == L.nonZeros());  // same seed, same graph
  CHECK(row_sums(A).sum() == Approx(8.0));
  CHECK(((A.diagonal() - L.diagonal()).array() > 0).count() == 4);
  CHECK_THROWS_AS(random_graph_laplacian({.n_nodes = 1}), InputError);
}

TEST_CASE("linalg: the PFV-shaped system has about 7 neighbours and Dirichlet faces",
          "[linalg]") {
  const PfvLikeSystem s = pfv_like_system({.n_points = 20000, .seed = 4});
  const SparseMatrix& A = s.matrix;
  CHECK(is_symmetric(A));
  CHECK(A.rows() + s.n_dirichlet + s.n_dropped == 20000);
  CHECK(s.n_dropped < 200);  // isolated points: P(no neighbour) = exp(-7) ~ 1e-3
  // Radius r = (21 / (4 pi n))^(1/3); the faces x < r/2 and x > 1 - r/2 hold a fraction r.
  const double r = std::cbrt(21.0 / (4.0 * 3.14159265358979 * 20000));
  CHECK(s.n_dirichlet == Approx(20000 * r).epsilon(0.15));
  const double neighbours = double(A.nonZeros() - A.rows()) / A.rows();
  CHECK(neighbours > 5.5);  // 7 inside, fewer near the faces and among dropped points
  CHECK(neighbours < 7.0);
  CHECK(s.rhs.minCoeff() >= 0.0);
  CHECK(s.rhs.maxCoeff() > 0.0);
  CHECK(row_sums(A).minCoeff() >= -1e-9 * A.diagonal().maxCoeff());
  CHECK(A.diagonal().minCoeff() > 0.0);
}
