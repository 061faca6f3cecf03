#include "linalg/detail/supernodal_sweeps.hpp"

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <utility>
#include <vector>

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

/// Forward sweep of supernode sn: w's rows below it get its updates, at the indices `rows`
/// gives (the factor's, or the plan's remapped ones).
inline void forward_supernode(const SupernodalFactor& L, const Index* rows, Index sn, const double* inverse_diagonal,
                              double* w, double* t) {
  const Index k1 = L.super[sn], ncol = L.super[sn + 1] - k1, nrow = L.pi[sn + 1] - L.pi[sn];
  const double* column = L.values + L.px[sn];
  const Index* r = rows + L.pi[sn];
  const double* inverse = inverse_diagonal + k1;
  if (ncol == 1) {
    const double z = w[k1] * inverse[0];
    w[k1] = z;
    for (Index i = 1; i < nrow; ++i) w[r[i]] -= column[i] * z;
    return;
  }
  std::copy(w + k1, w + k1 + ncol, t);
  std::fill(t + ncol, t + nrow, 0.0);
  for (Index j0 = 0; j0 < ncol; j0 += sweep_block)
    with_width(std::min(sweep_block, ncol - j0), [&](auto width) { forward_block<width()>(column, nrow, j0, inverse, t); });
  std::copy(t, t + ncol, w + k1);
  for (Index i = ncol; i < nrow; ++i) w[r[i]] += t[i];
}

/// Backward sweep of supernode sn (its rows below are solved already).
inline void backward_supernode(const SupernodalFactor& L, Index sn, const double* inverse_diagonal, double* w,
                               double* t) {
  const Index k1 = L.super[sn], ncol = L.super[sn + 1] - k1, nrow = L.pi[sn + 1] - L.pi[sn];
  const double* values = L.values + L.px[sn];
  const Index* r = L.rows + L.pi[sn];
  const double* inverse = inverse_diagonal + k1;
  if (ncol == 1) {
    double y = w[k1];
    for (Index i = 1; i < nrow; ++i) y -= values[i] * w[r[i]];
    w[k1] = y * inverse[0];
    return;
  }
  std::copy(w + k1, w + k1 + ncol, t);
  for (Index i = ncol; i < nrow; ++i) t[i] = w[r[i]];
  for (Index j0 = (ncol - 1) / sweep_block * sweep_block; j0 >= 0; j0 -= sweep_block)
    with_width(std::min(sweep_block, ncol - j0), [&](auto width) { backward_block<width()>(values, nrow, j0, inverse, t); });
  std::copy(t, t + ncol, w + k1);
}

/// Smallest factor [entries] worth splitting: below, the tasks' overhead (a few us) is most of
/// what a second thread could save.
constexpr Index min_split_cost = 50000;
/// A split is kept when the longer group plus the top cost at most this fraction of the whole.
constexpr double max_split_fraction = 0.8;

/// The plan of SweepPlan: takes the heaviest subtree's root off to the top until the subtrees
/// left balance in two groups (greedy: heaviest first into the lighter group), keeping the
/// plan whose longer group plus top is cheapest. Cost of a supernode: its entries plus its rows
/// (the gather or scatter) plus a constant for the per-supernode overhead.
SweepPlan plan_split(const SupernodalFactor& L) {
  SweepPlan plan;
  const Index ns = L.nsuper;
  std::vector<Index> super_of(static_cast<std::size_t>(L.n)), parent(static_cast<std::size_t>(ns), -1), first(static_cast<std::size_t>(ns));
  std::vector<double> cost(static_cast<std::size_t>(ns)), subtree(static_cast<std::size_t>(ns));
  std::vector<std::vector<Index>> children(static_cast<std::size_t>(ns));
  std::vector<Index> roots;
  double total = 0.0;
  std::iota(first.begin(), first.end(), Index{0});
  for (Index sn = 0; sn < ns; ++sn)
    for (Index k = L.super[sn]; k < L.super[sn + 1]; ++k) super_of[static_cast<std::size_t>(k)] = sn;
  for (Index sn = 0; sn < ns; ++sn) {
    const auto u = static_cast<std::size_t>(sn);
    const Index ncol = L.super[sn + 1] - L.super[sn], nrow = L.pi[sn + 1] - L.pi[sn];
    cost[u] = static_cast<double>(ncol * nrow + nrow + 16);
    total += cost[u];
    subtree[u] += cost[u];
    if (nrow > ncol) {
      const Index p = super_of[static_cast<std::size_t>(L.rows[L.pi[sn] + ncol])];
      if (p <= sn) return plan;  // not a postordered tree: no split
      parent[u] = p;
      subtree[static_cast<std::size_t>(p)] += subtree[u];
      first[static_cast<std::size_t>(p)] = std::min(first[static_cast<std::size_t>(p)], first[u]);
      children[static_cast<std::size_t>(p)].push_back(sn);
    } else {
      roots.push_back(sn);
    }
  }
  if (total < static_cast<double>(min_split_cost)) return plan;
  // A subtree is the range [first, root] only in postorder: check that each range holds just
  // the subtree's supernodes.
  std::vector<Index> size(static_cast<std::size_t>(ns), 1);
  for (Index sn = 0; sn < ns; ++sn)
    if (parent[static_cast<std::size_t>(sn)] >= 0) size[static_cast<std::size_t>(parent[static_cast<std::size_t>(sn)])] += size[static_cast<std::size_t>(sn)];
  for (Index sn = 0; sn < ns; ++sn)
    if (sn - first[static_cast<std::size_t>(sn)] + 1 != size[static_cast<std::size_t>(sn)]) return plan;

  std::vector<Index> frontier = roots, top, best_groups[2], best_top;
  double top_cost = 0.0, best = total;
  auto heavier = [&](Index a, Index b) { return subtree[static_cast<std::size_t>(a)] > subtree[static_cast<std::size_t>(b)] || (subtree[static_cast<std::size_t>(a)] == subtree[static_cast<std::size_t>(b)] && a < b); };
  for (int round = 0; round < 256 && !frontier.empty(); ++round) {
    std::sort(frontier.begin(), frontier.end(), heavier);
    std::vector<Index> groups[2];
    double load[2] = {0.0, 0.0};
    for (Index root : frontier) {
      const int g = load[1] < load[0] ? 1 : 0;
      groups[g].push_back(root);
      load[g] += subtree[static_cast<std::size_t>(root)];
    }
    const double span = std::max(load[0], load[1]) + top_cost;
    if (span < best && !groups[1].empty()) {
      best = span;
      best_groups[0] = groups[0];
      best_groups[1] = groups[1];
      best_top = top;
    }
    if (top_cost > 0.5 * total) break;
    const Index heaviest = frontier.front();  // off to the top, its children to the frontier
    frontier.erase(frontier.begin());
    top.push_back(heaviest);
    top_cost += cost[static_cast<std::size_t>(heaviest)];
    for (Index c : children[static_cast<std::size_t>(heaviest)]) frontier.push_back(c);
  }
  if (best > max_split_fraction * total) return plan;

  for (int g = 0; g < 2; ++g) {
    for (Index root : best_groups[g]) plan.group_ranges[g].push_back({first[static_cast<std::size_t>(root)], root});
    std::sort(plan.group_ranges[g].begin(), plan.group_ranges[g].end());
  }
  plan.top = best_top;
  std::sort(plan.top.begin(), plan.top.end());
  std::vector<Index> top_index(static_cast<std::size_t>(L.n), -1);
  for (Index sn : plan.top)
    for (Index k = L.super[sn]; k < L.super[sn + 1]; ++k) {
      top_index[static_cast<std::size_t>(k)] = static_cast<Index>(plan.top_columns.size());
      plan.top_columns.push_back(k);
    }
  const Index n_top = static_cast<Index>(plan.top_columns.size());
  plan.forward_rows.assign(L.rows, L.rows + L.pi[ns]);
  for (int g = 0; g < 2; ++g)
    for (const auto& [lo, hi] : plan.group_ranges[g])
      for (Index sn = lo; sn <= hi; ++sn) {
        const Index ncol = L.super[sn + 1] - L.super[sn];
        for (Index q = L.pi[sn] + ncol; q < L.pi[sn + 1]; ++q) {
          const Index t = top_index[static_cast<std::size_t>(L.rows[q])];
          if (t >= 0) plan.forward_rows[static_cast<std::size_t>(q)] = L.n + g * n_top + t;
        }
      }
  plan.split = true;
  return plan;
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
  work.plan = plan_split(L);
  work.w.resize(static_cast<std::size_t>(L.n) + 2 * work.plan.top_columns.size());
  for (auto& block : work.block) block.resize(static_cast<std::size_t>(widest));
}

void supernodal_solve(const SupernodalFactor& L, SweepWorkspace& work, const Eigen::VectorXd& b,
                      Eigen::VectorXd& x) {
  double* w = work.w.data();
  const double* inverse_diagonal = work.inverse_diagonal.data();
  const SweepPlan& plan = work.plan;
  for (Index k = 0; k < L.n; ++k) w[k] = b[L.perm ? L.perm[k] : k];
  if (!plan.split) {
    double* t = work.block[0].data();
    for (Index sn = 0; sn < L.nsuper; ++sn) forward_supernode(L, L.rows, sn, inverse_diagonal, w, t);  // L z = P b
    for (Index sn = L.nsuper; sn-- > 0;) backward_supernode(L, sn, inverse_diagonal, w, t);  // L' y = z
  } else {
    const Index n_top = static_cast<Index>(plan.top_columns.size());
    std::fill(w + L.n, w + L.n + 2 * n_top, 0.0);
    auto forward_group = [&](int g) {
      double* t = work.block[g].data();
      for (const auto& [lo, hi] : plan.group_ranges[g])
        for (Index sn = lo; sn <= hi; ++sn) forward_supernode(L, plan.forward_rows.data(), sn, inverse_diagonal, w, t);
    };
    auto backward_group = [&](int g) {
      double* t = work.block[g].data();
      for (auto range = plan.group_ranges[g].rbegin(); range != plan.group_ranges[g].rend(); ++range)
        for (Index sn = range->second; sn >= range->first; --sn) backward_supernode(L, sn, inverse_diagonal, w, t);
    };
#pragma omp task default(none) shared(forward_group)
    forward_group(1);
    forward_group(0);
#pragma omp taskwait
    for (Index k = 0; k < n_top; ++k) {
      double& top_row = w[plan.top_columns[static_cast<std::size_t>(k)]];
      top_row += w[L.n + k];
      top_row += w[L.n + n_top + k];
    }
    double* t = work.block[0].data();
    for (Index sn : plan.top) forward_supernode(L, L.rows, sn, inverse_diagonal, w, t);
    for (auto sn = plan.top.rbegin(); sn != plan.top.rend(); ++sn) backward_supernode(L, *sn, inverse_diagonal, w, t);
#pragma omp task default(none) shared(backward_group)
    backward_group(1);
    backward_group(0);
#pragma omp taskwait
  }
  x.resize(L.n);
  for (Index k = 0; k < L.n; ++k) x[L.perm ? L.perm[k] : k] = w[k];
}

}  // namespace p2f::linalg::detail
