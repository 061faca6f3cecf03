#include "linalg/detail/supernodal_sweeps.hpp"

#include <algorithm>
#include <cstddef>
#include <utility>

namespace p2f::linalg::detail {
namespace {

using Index = std::int64_t;

/// Single-column supernodes (37 % of a pore mesh's, 0.4 % of its factor) run a plain loop on
/// the work vector; the wider ones are copied to a dense block and swept in blocks of
/// `sweep_block` columns. Measured on the 5 668-unknown factor of config/oedometer.yaml, one
/// thread: plain loops up to 8 columns (as before) 222-228 us per solve, for single columns
/// only 162-190 us, none 172-198 us.
constexpr Index sweep_block = 4;

/// Forward sweep of columns [j0, j0 + B) of a supernode gathered in t (nrow rows, the diagonal
/// block's first): solves the block's own triangle, then updates every row below it.
template <Index B>
inline void forward_block(const double* column, Index nrow, Index j0, const double* inverse, double* t) {
  const double* c[B];
  double z[B];
  for (Index k = 0; k < B; ++k) c[k] = column + (j0 + k) * nrow;
  // The block's own triangle in registers: through t (which may alias L for the compiler)
  // every step would wait on a store forwarded to the next load.
  for (Index k = 0; k < B; ++k) z[k] = t[j0 + k];
  for (Index k = 0; k < B; ++k) {
    z[k] *= inverse[j0 + k];
    for (Index i = k + 1; i < B; ++i) z[i] -= c[k][j0 + i] * z[k];
  }
  for (Index k = 0; k < B; ++k) t[j0 + k] = z[k];
#pragma omp simd
  for (Index i = j0 + B; i < nrow; ++i) {
    double sum = c[0][i] * z[0];
    for (Index k = 1; k < B; ++k) sum += c[k][i] * z[k];
    t[i] -= sum;
  }
}

/// Backward sweep of columns [j0, j0 + B): t holds the solved rows below the block and the
/// right-hand side of its own rows on entry, those rows solved on exit.
template <Index B>
inline void backward_block(const double* column, Index nrow, Index j0, const double* inverse, double* t) {
  const double* c[B];
  double s[B];
  for (Index k = 0; k < B; ++k) c[k] = column + (j0 + k) * nrow;
  // The dot products of the block's columns with the rows below, in one pass (one load of t
  // per row) and in SIMD lanes: a fixed, deterministic order for a given build.
  if constexpr (B == 4) {
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
#pragma omp simd reduction(+ : s0, s1, s2, s3)
    for (Index i = j0 + B; i < nrow; ++i) {
      s0 += c[0][i] * t[i];
      s1 += c[1][i] * t[i];
      s2 += c[2][i] * t[i];
      s3 += c[3][i] * t[i];
    }
    s[0] = s0, s[1] = s1, s[2] = s2, s[3] = s3;
  } else {
    for (Index k = 0; k < B; ++k) {
      double sk = 0.0;
      const double* ck = c[k];
#pragma omp simd reduction(+ : sk)
      for (Index i = j0 + B; i < nrow; ++i) sk += ck[i] * t[i];
      s[k] = sk;
    }
  }
  double y[B];  // in registers, as forward
  for (Index k = B; k-- > 0;) {
    y[k] = t[j0 + k] - s[k];
    for (Index i = k + 1; i < B; ++i) y[k] -= c[k][j0 + i] * y[i];
    y[k] *= inverse[j0 + k];
  }
  for (Index k = 0; k < B; ++k) t[j0 + k] = y[k];
}

/// f(std::integral_constant<Index, B>) with B = width, for 1 <= width <= sweep_block.
template <typename F, Index... B>
inline void with_width(Index width, F&& f, std::integer_sequence<Index, B...>) {
  (void)((width == B + 1 ? (f(std::integral_constant<Index, B + 1>{}), true) : false) || ...);
}

template <typename F>
inline void with_width(Index width, F&& f) {
  with_width(width, std::forward<F>(f), std::make_integer_sequence<Index, sweep_block>{});
}

}  // namespace

void prepare_sweeps(const SupernodalFactor& L, SweepWorkspace& work) {
  work.inverse_diagonal.resize(static_cast<std::size_t>(L.n));
  Index widest = 0;
  for (Index sn = 0; sn < L.nsuper; ++sn) {
    const Index k1 = L.super[sn], ncol = L.super[sn + 1] - k1, nrow = L.pi[sn + 1] - L.pi[sn];
    const double* column = L.values + L.px[sn];
    for (Index j = 0; j < ncol; ++j) work.inverse_diagonal[static_cast<std::size_t>(k1 + j)] = 1.0 / column[j * nrow + j];
    widest = std::max(widest, nrow);
  }
  work.w.resize(static_cast<std::size_t>(L.n));
  work.block.resize(static_cast<std::size_t>(widest));
}

void supernodal_solve(const SupernodalFactor& L, SweepWorkspace& work, const Eigen::VectorXd& b,
                      Eigen::VectorXd& x) {
  double* w = work.w.data();
  double* t = work.block.data();
  const double* inverse_diagonal = work.inverse_diagonal.data();
  for (Index k = 0; k < L.n; ++k) w[k] = b[L.perm ? L.perm[k] : k];
  for (Index sn = 0; sn < L.nsuper; ++sn) {  // L z = P b
    const Index k1 = L.super[sn], ncol = L.super[sn + 1] - k1, nrow = L.pi[sn + 1] - L.pi[sn];
    const double* column = L.values + L.px[sn];
    const Index* r = L.rows + L.pi[sn];
    const double* inverse = inverse_diagonal + k1;
    if (ncol == 1) {
      const double z = w[k1] * inverse[0];
      w[k1] = z;
      for (Index i = 1; i < nrow; ++i) w[r[i]] -= column[i] * z;
      continue;
    }
    std::copy(w + k1, w + k1 + ncol, t);
    std::fill(t + ncol, t + nrow, 0.0);
    for (Index j0 = 0; j0 < ncol; j0 += sweep_block)
      with_width(std::min(sweep_block, ncol - j0), [&](auto width) { forward_block<width()>(column, nrow, j0, inverse, t); });
    std::copy(t, t + ncol, w + k1);
    for (Index i = ncol; i < nrow; ++i) w[r[i]] += t[i];
  }
  for (Index sn = L.nsuper; sn-- > 0;) {  // L' y = z
    const Index k1 = L.super[sn], ncol = L.super[sn + 1] - k1, nrow = L.pi[sn + 1] - L.pi[sn];
    const double* values = L.values + L.px[sn];
    const Index* r = L.rows + L.pi[sn];
    const double* inverse = inverse_diagonal + k1;
    if (ncol == 1) {
      double y = w[k1];
      for (Index i = 1; i < nrow; ++i) y -= values[i] * w[r[i]];
      w[k1] = y * inverse[0];
      continue;
    }
    std::copy(w + k1, w + k1 + ncol, t);
    for (Index i = ncol; i < nrow; ++i) t[i] = w[r[i]];
    for (Index j0 = (ncol - 1) / sweep_block * sweep_block; j0 >= 0; j0 -= sweep_block)
      with_width(std::min(sweep_block, ncol - j0), [&](auto width) { backward_block<width()>(values, nrow, j0, inverse, t); });
    std::copy(t, t + ncol, w + k1);
  }
  x.resize(L.n);
  for (Index k = 0; k < L.n; ++k) x[L.perm ? L.perm[k] : k] = w[k];
}

}  // namespace p2f::linalg::detail
