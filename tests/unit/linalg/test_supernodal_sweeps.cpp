// The supernodal forward and backward sweeps (linalg/detail/supernodal_sweeps.hpp) on factors
// laid out by hand: every path of the kernel (the plain loop of single columns, 4-column blocks
// and their narrower last block above), the scatter to the rows below a supernode, and the
// permutation, against Eigen's dense Cholesky of the same matrix.

#include "linalg/detail/supernodal_sweeps.hpp"
#include "linalg_test_support.hpp"

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include <numeric>

using namespace p2f::linalg;
using namespace p2f::linalg::detail;

namespace {

/// A dense SPD matrix of size n with a condition number of about 1e3.
Eigen::MatrixXd spd_matrix(Eigen::Index n, unsigned seed) {
  const Eigen::VectorXd r = test::random_vector(n * n, seed);
  const Eigen::MatrixXd B = Eigen::Map<const Eigen::MatrixXd>(r.data(), n, n);
  Eigen::MatrixXd A = B * B.transpose() / static_cast<double>(n);
  A.diagonal().array() += 1e-3 * A.diagonal().mean() + 1e-3;
  return A;
}

/// A supernodal factor laid out by hand, in the arrays SupernodalFactor views.
struct HandFactor {
  std::vector<std::int64_t> super, pi, px, rows, perm;
  std::vector<double> values;
  SupernodalFactor view(bool permuted = false) const {
    SupernodalFactor L;
    L.n = super.back();
    L.nsuper = static_cast<std::int64_t>(super.size()) - 1;
    L.perm = permuted ? perm.data() : nullptr;
    L.super = super.data();
    L.pi = pi.data();
    L.px = px.data();
    L.rows = rows.data();
    L.values = values.data();
    return L;
  }
};

/// The dense factor L of P A P' split into two supernodes: columns [0, k) with all n rows
/// (rows [k, n) are the block below, scattered into the second supernode), then [k, n).
HandFactor split_factor(const Eigen::MatrixXd& factor, Eigen::Index k, std::vector<std::int64_t> perm) {
  const Eigen::Index n = factor.rows();
  HandFactor f;
  f.super = {0, k, n};
  f.pi = {0, n, n + (n - k)};
  f.px = {0, n * k, n * k + (n - k) * (n - k)};
  f.rows.resize(static_cast<std::size_t>(n + (n - k)));
  std::iota(f.rows.begin(), f.rows.begin() + n, 0);
  std::iota(f.rows.begin() + n, f.rows.end(), k);
  for (Eigen::Index j = 0; j < k; ++j)
    for (Eigen::Index i = 0; i < n; ++i) f.values.push_back(factor(i, j));
  for (Eigen::Index j = k; j < n; ++j)
    for (Eigen::Index i = k; i < n; ++i) f.values.push_back(factor(i, j));
  f.perm = std::move(perm);
  return f;
}

}  // namespace

TEST_CASE("linalg: the supernodal sweeps solve with factors of every supernode width", "[linalg]") {
  // Width 1 takes the plain loop, 2-21 the 4-column blocks with a last block of 1 to 4.
  // Tolerance 1e-12 on the forward error: the matrices' condition number is ~1e3-1e4, so a
  // backward-stable solve (error ~ n eps kappa) is near 1e-12 at worst and a wrong index or a
  // missed update is O(1).
  for (Eigen::Index k = 1; k <= 21; ++k) {
    for (Eigen::Index below : {Eigen::Index{1}, Eigen::Index{3}, Eigen::Index{12}}) {
      const Eigen::Index n = k + below;
      const Eigen::MatrixXd A = spd_matrix(n, static_cast<unsigned>(7 * k + below));
      std::vector<std::int64_t> perm(static_cast<std::size_t>(n));
      for (Eigen::Index i = 0; i < n; ++i) perm[static_cast<std::size_t>(i)] = (5 * i + 3) % n;  // not the identity
      for (bool permuted : {false, true}) {
        INFO("width " << k << ", " << below << " rows below, permuted " << permuted);
        Eigen::MatrixXd PAP(n, n);
        for (Eigen::Index i = 0; i < n; ++i)
          for (Eigen::Index j = 0; j < n; ++j)
            PAP(i, j) = permuted ? A(perm[static_cast<std::size_t>(i)], perm[static_cast<std::size_t>(j)]) : A(i, j);
        // A permutation of 5 i + 3 mod n is one only when gcd(5, n) = 1: skip the others.
        if (permuted && n % 5 == 0) continue;
        const Eigen::MatrixXd factor = PAP.llt().matrixL();
        const HandFactor f = split_factor(factor, k, perm);
        const SupernodalFactor L = f.view(permuted);
        SweepWorkspace work;
        prepare_sweeps(L, work);
        const Eigen::VectorXd exact = test::random_vector(n, static_cast<unsigned>(k));
        const Eigen::VectorXd b = A * exact;
        Eigen::VectorXd x;
        supernodal_solve(L, work, b, x);
        CHECK((x - exact).norm() / exact.norm() <= 1e-12);
        // Same factor, another right-hand side: the work space is reused.
        const Eigen::VectorXd other = test::random_vector(n, static_cast<unsigned>(100 + k));
        supernodal_solve(L, work, A * other, x);
        CHECK((x - other).norm() / other.norm() <= 1e-12);
      }
    }
  }
}

namespace {

/// Two uncoupled blocks of k unknowns and a separator of s coupled to both: the dense factor
/// laid out as three supernodes A = [0, k), B = [k, 2k) (each with the separator's rows below)
/// and S = [2k, 2k + s), an elimination tree of two leaves under one root.
struct ArrowFactor : HandFactor {
  Eigen::MatrixXd A;
};

ArrowFactor arrow_factor(Eigen::Index k, Eigen::Index s) {
  const Eigen::Index n = 2 * k + s;
  ArrowFactor f;
  f.A = spd_matrix(n, 3);
  f.A.block(0, k, k, k).setZero();  // the two blocks do not touch
  f.A.block(k, 0, k, k).setZero();
  f.A.diagonal().array() += f.A.cwiseAbs().rowwise().sum().array();  // still SPD: diagonally dominant
  const Eigen::MatrixXd factor = f.A.llt().matrixL();
  f.super = {0, k, 2 * k, n};
  f.pi = {0, k + s, 2 * (k + s), 2 * (k + s) + s};
  for (Eigen::Index block = 0; block < 2; ++block) {
    f.px.push_back(static_cast<std::int64_t>(f.values.size()));
    for (Eigen::Index i = 0; i < k; ++i) f.rows.push_back(block * k + i);
    for (Eigen::Index i = 0; i < s; ++i) f.rows.push_back(2 * k + i);
    for (Eigen::Index j = block * k; j < (block + 1) * k; ++j) {
      for (Eigen::Index i = block * k; i < (block + 1) * k; ++i) f.values.push_back(factor(i, j));
      for (Eigen::Index i = 2 * k; i < n; ++i) f.values.push_back(factor(i, j));
    }
  }
  f.px.push_back(static_cast<std::int64_t>(f.values.size()));
  for (Eigen::Index i = 0; i < s; ++i) f.rows.push_back(2 * k + i);
  for (Eigen::Index j = 2 * k; j < n; ++j)
    for (Eigen::Index i = 2 * k; i < n; ++i) f.values.push_back(factor(i, j));
  f.px.push_back(static_cast<std::int64_t>(f.values.size()));
  return f;
}

}  // namespace

TEST_CASE("linalg: the sweeps split a two-leaf elimination tree and give the same bits on two threads",
          "[linalg]") {
  // Large enough to be split (min_split_cost): two leaves of 160 columns, a root of 24.
  const ArrowFactor f = arrow_factor(160, 24);
  const SupernodalFactor L = f.view();
  SweepWorkspace work;
  prepare_sweeps(L, work);
  REQUIRE(work.plan.split);
  CHECK(work.plan.top == std::vector<std::int64_t>{2});
  CHECK(work.plan.top_columns.size() == 24);
  CHECK(work.plan.group_ranges[0].size() == 1);
  CHECK(work.plan.group_ranges[1].size() == 1);
  const Eigen::VectorXd exact = test::random_vector(L.n, 8);
  const Eigen::VectorXd b = f.A * exact;
  Eigen::VectorXd serial;
  supernodal_solve(L, work, b, serial);
  CHECK((serial - exact).norm() / exact.norm() <= 1e-12);  // as the test above
  for (int round = 0; round < 20; ++round) {
    Eigen::VectorXd teamed;
#pragma omp parallel num_threads(2)
#pragma omp single
    supernodal_solve(L, work, b, teamed);
    CHECK((teamed.array() == serial.array()).all());
  }

  // A small factor stays in one piece.
  const ArrowFactor small = arrow_factor(20, 4);
  SweepWorkspace small_work;
  prepare_sweeps(small.view(), small_work);
  CHECK_FALSE(small_work.plan.split);
  Eigen::VectorXd x;
  const Eigen::VectorXd y = test::random_vector(small.view().n, 9);
  supernodal_solve(small.view(), small_work, small.A * y, x);
  CHECK((x - y).norm() / y.norm() <= 1e-12);
}
