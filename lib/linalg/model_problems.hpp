#pragma once
/// \file Model SPD systems with the structure of the PFV pressure system (docs/model.md
/// section 4), for tests and benchmarks of the solvers. All quantities are dimensionless:
/// unit grid spacing, unit cube, conductance-like weights [-].
///
/// Each matrix is the weighted graph Laplacian L (L_ii = sum_j g_ij, L_ij = -g_ij) of the
/// unknowns, plus on the diagonal the conductances to eliminated Dirichlet neighbours: an
/// irreducibly diagonally dominant M-matrix, hence SPD, when every connected cluster has at
/// least one Dirichlet connection. Matrices are full symmetric and compressed (the convention
/// of spd_solver.hpp).

#include "linalg/spd_solver.hpp"

#include <cstdint>

namespace p2f::linalg {

/// 7-point finite-difference Laplacian on an nx x ny x nz grid of unknowns (each >= 1) whose
/// outside neighbours are Dirichlet nodes eliminated into the diagonal: every row has diagonal
/// 6 and -1 per grid neighbour. Unknown (i, j, k) has index i + nx (j + ny k).
SparseMatrix grid_laplacian(int nx, int ny, int nz);

/// A random connected graph whose weighted Laplacian is the matrix.
struct RandomGraphParams {
  /// Unknowns [-], >= 2.
  int n_nodes = 1000;
  /// Random edges per node on top of a random spanning tree [-], >= 0.
  int extra_edges_per_node = 3;
  /// Edge weights are 10^u, u uniform in [0, weight_decades] [-], >= 0.
  double weight_decades = 3.0;
  /// Nodes given a Dirichlet connection (a positive diagonal term) [-], in [0, n_nodes]; 0
  /// leaves the pure graph Laplacian, singular with null vector (1, ..., 1).
  int n_dirichlet_nodes = 3;
  /// Weight of each Dirichlet connection [-], > 0.
  double dirichlet_weight = 1.0;
  /// Seed of the random generator.
  std::uint64_t seed = 1;
};

/// The weighted Laplacian of a random graph (spanning tree + random edges) plus
/// `dirichlet_weight` on the diagonal of `n_dirichlet_nodes` distinct random nodes.
SparseMatrix random_graph_laplacian(const RandomGraphParams& params);

/// A PFV-shaped system: points in the unit cube, throats between points closer than a radius.
struct PfvLikeParams {
  /// Points drawn uniformly in the unit cube, Dirichlet ones included [-], >= 8.
  std::int64_t n_points = 100000;
  /// Mean number of neighbours of an interior point [-], > 0; sets the connection radius
  /// r = (3 k / (4 pi n))^(1/3). About 7 for a PFV pore mesh (4 facets of a tetrahedron and
  /// the second-neighbour-like coupling of irregular meshes).
  double mean_neighbours = 7.0;
  /// Conductances are 10^u, u uniform in [0, conductance_decades] [-], >= 0.
  double conductance_decades = 3.0;
  /// Seed of the random generator.
  std::uint64_t seed = 1;
};

/// A PFV-shaped system and its description.
struct PfvLikeSystem {
  /// Full symmetric SPD matrix, unknowns numbered in a spatial (cell-by-cell) order as a
  /// meshing library would give.
  SparseMatrix matrix;
  /// Right-hand side from the eliminated Dirichlet points: pressure 1 on points within r/2 of
  /// the face x = 0, 0 on those within r/2 of x = 1.
  Eigen::VectorXd rhs;
  /// Points that became Dirichlet conditions [-].
  std::int64_t n_dirichlet = 0;
  /// Points left out because their cluster touches no Dirichlet point (they would make the
  /// matrix singular; the PFV code detects such clusters) [-].
  std::int64_t n_dropped = 0;
};

/// Builds the system of a random geometric graph: O(n) expected time and memory (cell binning).
PfvLikeSystem pfv_like_system(const PfvLikeParams& params);

}  // namespace p2f::linalg
