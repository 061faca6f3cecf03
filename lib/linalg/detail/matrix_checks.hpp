#pragma once
/// \file Checks of the matrices and vectors handed to an SpdSolver (structure, values), shared
/// by both backends. Each returns a Status naming the first offending entry.

#include "linalg/spd_solver.hpp"

#include <cstdint>

namespace p2f::linalg::detail {

/// What identifies a sparsity pattern: its size and a hash of its index arrays.
struct PatternFingerprint {
  std::int64_t n_rows = -1;
  std::int64_t n_nonzeros = -1;
  std::uint64_t hash = 0;

  bool operator==(const PatternFingerprint&) const = default;
};

/// Fingerprint of the pattern of a compressed matrix: O(nnz), FNV-1a over both index arrays.
PatternFingerprint fingerprint(const SparseMatrix& A);

/// Structure of a matrix an SpdSolver accepts: non-empty, square, compressed, inner indices
/// strictly increasing in each column (sorted, no duplicates), as many entries strictly below
/// the diagonal as strictly above (so both triangles are stored). `invalid_input` otherwise.
Status check_structure(const SparseMatrix& A);

/// Values of a matrix an SpdSolver accepts: all finite (`invalid_input` otherwise) and every
/// diagonal entry present and > 0, a necessary condition of positive definiteness (`singular`
/// otherwise, naming the row).
Status check_values(const SparseMatrix& A);

/// Whether every entry is finite; otherwise `invalid_input` naming the first bad index of the
/// vector called `name`.
Status check_finite(const Eigen::VectorXd& v, const char* name);

/// Whether ||A - A^T||_F <= tolerance * ||A||_F. O(nnz log nnz): for debug assertions.
bool is_symmetric(const SparseMatrix& A, double tolerance = 1e-12);

}  // namespace p2f::linalg::detail
