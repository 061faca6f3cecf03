#pragma once
/// \file Forward and backward sweeps x = A^-1 b over a supernodal Cholesky factor
/// A(p, p) = L L' in CHOLMOD's layout, without CHOLMOD's headers (so the file is small and the
/// sweeps are tested on their own).
///
/// Supernode s has columns super[s]..super[s+1]-1 and a column-major block of pi[s+1]-pi[s]
/// rows at values + px[s], its row indices at rows + pi[s], the diagonal block first.
///
/// Cost on pore meshes (the 5 668-unknown factor of config/oedometer.yaml: 901 supernodes,
/// 3.05 MB of L; one core of the 2-core EPYC VM): the sweeps are not bound by bandwidth (two
/// passes over 3 MB take ~85 us at the 73 GB/s one core streams from cache) but by the
/// dependency chain through each supernode's diagonal block and by per-supernode overhead.
/// Hence the diagonal's reciprocals are kept (a multiply, not a divide, on the chain), and
/// supernodes of more than one column are copied to a dense block and swept 4 columns at a
/// time: one pass over the rows below a block reads 4 columns of L against one load (and,
/// forward, one store) of the work vector, and the backward dot products run in SIMD lanes.
/// 162-190 us per solve against 222-228 us for the previous sweeps (plain loops up to 8
/// columns, Eigen's triangular solve and gemv above), in the same process.
///
/// Two threads: the elimination tree's subtrees below the top separator are split in two
/// groups of about equal work (SweepPlan; on that factor the longer group plus the top is 66 %
/// of the whole), swept as OpenMP tasks when the caller is inside a parallel region:
/// bench_pressure_solve 120-130 us per solve in a 2-thread team against 154-197 us alone.

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace p2f::linalg::detail {

/// Read-only view of a supernodal LL' factor (CHOLMOD's arrays, 64-bit indices).
struct SupernodalFactor {
  std::int64_t n = 0;                  ///< unknowns
  std::int64_t nsuper = 0;             ///< supernodes
  const std::int64_t* perm = nullptr;  ///< fill-reducing permutation p (nullptr: identity)
  const std::int64_t* super = nullptr; ///< first column of each supernode [nsuper + 1]
  const std::int64_t* pi = nullptr;    ///< start of each supernode's row indices [nsuper + 1]
  const std::int64_t* px = nullptr;    ///< start of each supernode's values [nsuper + 1]
  const std::int64_t* rows = nullptr;  ///< row indices
  const double* values = nullptr;      ///< column-major blocks
};

/// How the sweeps split the elimination tree in two (set by prepare_sweeps()).
///
/// Subtrees of the supernodal elimination tree touch disjoint rows except their common
/// ancestors' (the top). The plan takes the top supernodes off the tree until the subtrees left
/// fall into two groups of about equal work; each group is swept as an OpenMP task (run inline
/// outside a parallel region), the top alone between the two sweeps. The forward sweep of a
/// group adds its updates of the top rows into the group's own accumulators (rows remapped past
/// n), summed into the top rows in a fixed order afterwards: the same operations in the same
/// order whichever thread runs a group, so one thread and two give the same bits.
struct SweepPlan {
  /// Supernode ranges [first, last] (each a subtree, in postorder) of each group.
  std::vector<std::pair<std::int64_t, std::int64_t>> group_ranges[2];
  /// The top supernodes, ascending.
  std::vector<std::int64_t> top;
  /// Top columns, ascending; the accumulators of group g for top column top_columns[k] are
  /// w[n + g top_columns.size() + k].
  std::vector<std::int64_t> top_columns;
  /// Row indices for the forward sweep (the factor's, top rows of group supernodes remapped).
  std::vector<std::int64_t> forward_rows;
  /// False: no useful split (small or chain-like tree); the sweeps run in one piece.
  bool split = false;
};

/// Work space of the sweeps, kept between solves with the same factor.
struct SweepWorkspace {
  std::vector<double> inverse_diagonal;  ///< 1 / L(j, j), set by prepare_sweeps()
  std::vector<double> w;                 ///< permuted right-hand side, then solution (+ accumulators)
  std::vector<double> block[2];          ///< one supernode's rows, per group
  SweepPlan plan;
};

/// Fills `work.inverse_diagonal` and sizes the work vectors for `L`; call once per factor.
void prepare_sweeps(const SupernodalFactor& L, SweepWorkspace& work);

/// x = A^-1 b by the forward sweep L z = P b and the backward sweep L' y = z, x = P' y.
/// Deterministic: the same operations in the same order for a given factor and build, for any
/// number of threads. Called inside an OpenMP parallel region (e.g. from a `single` block), the
/// two groups of the plan run as tasks of that team; elsewhere in sequence.
void supernodal_solve(const SupernodalFactor& L, SweepWorkspace& work, const Eigen::VectorXd& b,
                      Eigen::VectorXd& x);

}  // namespace p2f::linalg::detail
