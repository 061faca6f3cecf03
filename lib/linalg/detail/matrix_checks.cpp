#include "linalg/detail/matrix_checks.hpp"

#include <fmt/format.h>

#include <cmath>

namespace p2f::linalg::detail {
namespace {

constexpr std::uint64_t fnv_offset = 14695981039346656037ull;
constexpr std::uint64_t fnv_prime = 1099511628211ull;

void hash_ints(std::uint64_t& h, const int* data, std::int64_t count) {
  for (std::int64_t k = 0; k < count; ++k) {
    h ^= static_cast<std::uint32_t>(data[k]);
    h *= fnv_prime;
  }
}

Status bad_structure(std::string message) {
  return Status::failure(StatusCode::invalid_input, "linalg: " + std::move(message));
}

}  // namespace

PatternFingerprint fingerprint(const SparseMatrix& A) {
  PatternFingerprint f;
  f.n_rows = A.rows();
  f.n_nonzeros = A.nonZeros();
  f.hash = fnv_offset;
  hash_ints(f.hash, A.outerIndexPtr(), A.outerSize() + 1);
  hash_ints(f.hash, A.innerIndexPtr(), A.nonZeros());
  return f;
}

Status check_structure(const SparseMatrix& A) {
  if (A.rows() != A.cols())
    return bad_structure(fmt::format("the matrix is {} x {} (must be square)", A.rows(), A.cols()));
  if (A.rows() == 0) return bad_structure("the matrix is empty (0 unknowns)");
  if (!A.isCompressed())
    return bad_structure("the matrix is not in compressed mode (call makeCompressed() first)");
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  std::int64_t below = 0;
  std::int64_t above = 0;
  for (int col = 0; col < A.cols(); ++col) {
    for (int p = outer[col]; p < outer[col + 1]; ++p) {
      if (p > outer[col] && inner[p] <= inner[p - 1])
        return bad_structure(fmt::format(
            "column {} has unsorted or duplicate row indices ({} after {})", col, inner[p],
            inner[p - 1]));
      below += inner[p] > col;
      above += inner[p] < col;
    }
  }
  if (below != above)
    return bad_structure(fmt::format(
        "the matrix has {} entries below the diagonal and {} above (pass the full symmetric "
        "matrix, both triangles)",
        below, above));
  return Status::success();
}

Status check_values(const SparseMatrix& A) {
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* values = A.valuePtr();
  for (int col = 0; col < A.cols(); ++col) {
    double diagonal = 0.0;
    for (int p = outer[col]; p < outer[col + 1]; ++p) {
      if (!std::isfinite(values[p]))
        return Status::failure(StatusCode::invalid_input,
                               fmt::format("linalg: A({}, {}) = {} (must be finite)", inner[p],
                                           col, values[p]));
      if (inner[p] == col) diagonal = values[p];
    }
    if (!(diagonal > 0.0))
      return Status::failure(
          StatusCode::singular,
          fmt::format("linalg: the matrix is not positive definite: diagonal A({0}, {0}) = {1} "
                      "(must be > 0; an empty row or a pore without conductance?)",
                      col, diagonal));
  }
  return Status::success();
}

Status check_finite(const Eigen::VectorXd& v, const char* name) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i]))
      return Status::failure(StatusCode::invalid_input,
                             fmt::format("linalg: {}[{}] = {} (must be finite)", name, i, v[i]));
  }
  return Status::success();
}

bool is_symmetric(const SparseMatrix& A, double tolerance) {
  if (A.rows() != A.cols()) return false;
  const SparseMatrix transpose = A.transpose();
  return (A - transpose).norm() <= tolerance * A.norm();
}

}  // namespace p2f::linalg::detail
