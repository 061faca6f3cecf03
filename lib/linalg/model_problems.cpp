#include "linalg/model_problems.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>
#include <vector>

namespace p2f::linalg {
namespace {

using Triplet = Eigen::Triplet<double, int>;

void require(bool ok, const char* key, const std::string& value, const char* rule) {
  if (!ok) throw input_error({}, key, value, rule);
}

/// Adds the four entries of an edge of weight g between unknowns a and b.
void add_edge(std::vector<Triplet>& t, int a, int b, double g) {
  t.emplace_back(a, a, g);
  t.emplace_back(b, b, g);
  t.emplace_back(a, b, -g);
  t.emplace_back(b, a, -g);
}

SparseMatrix from_triplets(int n, const std::vector<Triplet>& triplets) {
  SparseMatrix A(n, n);
  A.setFromTriplets(triplets.begin(), triplets.end());
  A.makeCompressed();
  return A;
}

/// Disjoint sets with path halving.
class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  std::size_t find(std::size_t a) {
    while (parent_[a] != a) a = parent_[a] = parent_[parent_[a]];
    return a;
  }
  void unite(std::size_t a, std::size_t b) { parent_[find(a)] = find(b); }

 private:
  std::vector<std::size_t> parent_;
};

/// Points in the unit cube sorted cell by cell, with the cells' ranges.
struct BinnedPoints {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::int64_t> cell_start;  // size m^3 + 1
  int cells_per_axis = 1;

  int cell_coordinate(double x) const {
    return std::min(cells_per_axis - 1, static_cast<int>(x * cells_per_axis));
  }
  std::int64_t cell_of(const Eigen::Vector3d& p) const {
    const std::int64_t m = cells_per_axis;
    return cell_coordinate(p.x()) + m * (cell_coordinate(p.y()) + m * cell_coordinate(p.z()));
  }
};

BinnedPoints bin_random_points(std::int64_t n, double radius, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::Vector3d> raw(static_cast<std::size_t>(n));
  for (auto& p : raw) p = Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
  BinnedPoints bins;
  bins.cells_per_axis = std::max(1, static_cast<int>(1.0 / radius));  // cell size >= radius
  const std::int64_t m = bins.cells_per_axis;
  bins.cell_start.assign(static_cast<std::size_t>(m * m * m + 1), 0);
  for (const auto& p : raw) ++bins.cell_start[static_cast<std::size_t>(bins.cell_of(p) + 1)];
  std::partial_sum(bins.cell_start.begin(), bins.cell_start.end(), bins.cell_start.begin());
  std::vector<std::int64_t> next(bins.cell_start.begin(), bins.cell_start.end() - 1);
  bins.points.resize(raw.size());
  for (const auto& p : raw) bins.points[static_cast<std::size_t>(next[bins.cell_of(p)]++)] = p;
  return bins;
}

struct Edge {
  std::int64_t a, b;
  double g;
};

/// Pairs closer than `radius`, each once (a < b), with log-uniform weights.
std::vector<Edge> close_pairs(const BinnedPoints& bins, double radius, double decades,
                              std::mt19937_64& rng) {
  std::uniform_real_distribution<double> exponent(0.0, decades);
  const int m = bins.cells_per_axis;
  std::vector<Edge> edges;
  for (std::size_t a = 0; a < bins.points.size(); ++a) {
    const Eigen::Vector3d& pa = bins.points[a];
    const int cx = bins.cell_coordinate(pa.x()), cy = bins.cell_coordinate(pa.y()),
              cz = bins.cell_coordinate(pa.z());
    for (int z = std::max(0, cz - 1); z <= std::min(m - 1, cz + 1); ++z)
      for (int y = std::max(0, cy - 1); y <= std::min(m - 1, cy + 1); ++y)
        for (int x = std::max(0, cx - 1); x <= std::min(m - 1, cx + 1); ++x) {
          const std::int64_t cell = x + std::int64_t{m} * (y + std::int64_t{m} * z);
          for (std::int64_t b = bins.cell_start[cell]; b < bins.cell_start[cell + 1]; ++b)
            if (b > static_cast<std::int64_t>(a) && (bins.points[b] - pa).norm() < radius)
              edges.push_back({static_cast<std::int64_t>(a), b, std::pow(10.0, exponent(rng))});
        }
  }
  return edges;
}

/// What each point of a PFV-shaped system is: a Dirichlet point (its pressure) or an unknown
/// (its index), or neither when its cluster touches no Dirichlet point.
struct PointRoles {
  std::vector<double> pressure;  // 1 (face x = 0), 0 (face x = 1), NaN for the others
  std::vector<int> unknown;      // index of the unknown, -1 for Dirichlet and dropped points
  int n_unknowns = 0;
  std::int64_t n_dirichlet = 0;
  std::int64_t n_dropped = 0;
};

PointRoles assign_roles(const BinnedPoints& bins, const std::vector<Edge>& edges, double radius) {
  const std::size_t n = bins.points.size();
  PointRoles roles;
  roles.pressure.assign(n, std::nan(""));
  roles.unknown.assign(n, -1);
  UnionFind clusters(n + 1);  // element n stands for the Dirichlet boundary
  for (std::size_t a = 0; a < n; ++a) {
    const double x = bins.points[a].x();
    if (x < radius / 2 || x > 1.0 - radius / 2) {
      roles.pressure[a] = x < 0.5 ? 1.0 : 0.0;
      clusters.unite(a, n);
      ++roles.n_dirichlet;
    }
  }
  for (const Edge& e : edges)
    clusters.unite(static_cast<std::size_t>(e.a), static_cast<std::size_t>(e.b));
  for (std::size_t a = 0; a < n; ++a) {
    if (!std::isnan(roles.pressure[a])) continue;
    if (clusters.find(a) == clusters.find(n))
      roles.unknown[a] = roles.n_unknowns++;
    else
      ++roles.n_dropped;
  }
  return roles;
}

}  // namespace

SparseMatrix grid_laplacian(int nx, int ny, int nz) {
  require(nx >= 1 && ny >= 1 && nz >= 1, "grid", fmt::format("{} x {} x {}", nx, ny, nz),
          "each size must be >= 1");
  const auto index = [&](int i, int j, int k) { return i + nx * (j + ny * k); };
  std::vector<Triplet> t;
  t.reserve(static_cast<std::size_t>(nx) * ny * nz * 7);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int row = index(i, j, k);
        t.emplace_back(row, row, 6.0);  // outside neighbours are eliminated Dirichlet nodes
        if (i > 0) t.emplace_back(row, index(i - 1, j, k), -1.0);
        if (i + 1 < nx) t.emplace_back(row, index(i + 1, j, k), -1.0);
        if (j > 0) t.emplace_back(row, index(i, j - 1, k), -1.0);
        if (j + 1 < ny) t.emplace_back(row, index(i, j + 1, k), -1.0);
        if (k > 0) t.emplace_back(row, index(i, j, k - 1), -1.0);
        if (k + 1 < nz) t.emplace_back(row, index(i, j, k + 1), -1.0);
      }
  return from_triplets(nx * ny * nz, t);
}

SparseMatrix random_graph_laplacian(const RandomGraphParams& p) {
  const int n = p.n_nodes;
  require(n >= 2, "n_nodes", std::to_string(n), "must be >= 2");
  require(p.extra_edges_per_node >= 0, "extra_edges_per_node",
          std::to_string(p.extra_edges_per_node), "must be >= 0");
  require(p.weight_decades >= 0, "weight_decades", fmt::format("{}", p.weight_decades),
          "must be >= 0");
  require(p.n_dirichlet_nodes >= 0 && p.n_dirichlet_nodes <= n, "n_dirichlet_nodes",
          std::to_string(p.n_dirichlet_nodes), "must be in [0, n_nodes]");
  require(p.dirichlet_weight > 0, "dirichlet_weight", fmt::format("{}", p.dirichlet_weight),
          "must be > 0");
  std::mt19937_64 rng(p.seed);
  std::uniform_real_distribution<double> exponent(0.0, p.weight_decades);
  const auto weight = [&] { return std::pow(10.0, exponent(rng)); };
  std::vector<Triplet> t;
  for (int i = 1; i < n; ++i)  // random spanning tree: the graph is connected
    add_edge(t, i, std::uniform_int_distribution<int>(0, i - 1)(rng), weight());
  std::uniform_int_distribution<int> any(0, n - 1);
  for (int i = 0; i < n; ++i)
    for (int e = 0; e < p.extra_edges_per_node; ++e) {
      const int j = any(rng);
      if (j != i) add_edge(t, i, j, weight());
    }
  std::vector<int> nodes(static_cast<std::size_t>(n));
  std::iota(nodes.begin(), nodes.end(), 0);
  std::shuffle(nodes.begin(), nodes.end(), rng);
  for (int d = 0; d < p.n_dirichlet_nodes; ++d)
    t.emplace_back(nodes[d], nodes[d], p.dirichlet_weight);
  return from_triplets(n, t);
}

PfvLikeSystem pfv_like_system(const PfvLikeParams& p) {
  require(p.n_points >= 8 && p.n_points < (std::int64_t{1} << 31), "n_points",
          std::to_string(p.n_points), "must be in [8, 2^31)");
  require(p.mean_neighbours > 0, "mean_neighbours", fmt::format("{}", p.mean_neighbours),
          "must be > 0");
  require(p.conductance_decades >= 0, "conductance_decades",
          fmt::format("{}", p.conductance_decades), "must be >= 0");
  std::mt19937_64 rng(p.seed);
  const double n = static_cast<double>(p.n_points);
  const double radius = std::cbrt(3.0 * p.mean_neighbours / (4.0 * std::numbers::pi * n));
  const BinnedPoints bins = bin_random_points(p.n_points, radius, rng);
  const std::vector<Edge> edges = close_pairs(bins, radius, p.conductance_decades, rng);
  const PointRoles roles = assign_roles(bins, edges, radius);

  PfvLikeSystem system;
  system.n_dirichlet = roles.n_dirichlet;
  system.n_dropped = roles.n_dropped;
  system.rhs.setZero(roles.n_unknowns);
  std::vector<Triplet> t;
  t.reserve(4 * edges.size());
  // Edge to an eliminated Dirichlet point: g on the diagonal, g p_D on the right-hand side.
  const auto to_boundary = [&](int u, std::int64_t other, double g) {
    const double p_other = roles.pressure[static_cast<std::size_t>(other)];
    if (u < 0 || std::isnan(p_other)) return;
    t.emplace_back(u, u, g);
    system.rhs[u] += g * p_other;
  };
  for (const Edge& e : edges) {
    const int ua = roles.unknown[static_cast<std::size_t>(e.a)];
    const int ub = roles.unknown[static_cast<std::size_t>(e.b)];
    if (ua >= 0 && ub >= 0) add_edge(t, ua, ub, e.g);
    to_boundary(ua, e.b, e.g);
    to_boundary(ub, e.a, e.g);
  }
  system.matrix = from_triplets(roles.n_unknowns, t);
  return system;
}

}  // namespace p2f::linalg
