#include "pfv/fluid_forces.hpp"

#include "core/error.hpp"

#include <fmt/format.h>
#include <omp.h>

namespace p2f::pfv {

FluidForceOperator build_force_operator(const PoreMesh& mesh, const PoreGeometry& geometry,
                                        std::span<const ThroatShares> shares, std::size_t n_spheres,
                                        const FluidForceParams& params) {
  if (shares.size() != geometry.throats.size())
    throw RunError(fmt::format("fluid forces: {} throat shares for {} throats", shares.size(), geometry.throats.size()));
  FluidForceOperator op;
  // Per throat and sphere: the force per unit pressure drop.
  std::vector<std::int64_t> count(n_spheres + 1, 0);
  for (const ThroatShares& s : shares)
    for (int m = 0; m < s.n_spheres; ++m) ++count[static_cast<std::size_t>(s.sphere[static_cast<std::size_t>(m)]) + 1];
  for (std::size_t i = 0; i < n_spheres; ++i) count[i + 1] += count[i];
  op.first = count;
  op.terms.resize(static_cast<std::size_t>(op.first.back()));
  std::vector<std::int64_t> next(op.first.begin(), op.first.end() - 1);
  for (std::size_t t = 0; t < shares.size(); ++t) {
    const ThroatShares& s = shares[t];
    const Throat& th = geometry.throats[t];
    const std::array<Vec3, 3> c = throat_force_coefficients(s, params);
    for (int m = 0; m < s.n_spheres; ++m) {
      const auto mm = static_cast<std::size_t>(m);
      op.terms[static_cast<std::size_t>(next[static_cast<std::size_t>(s.sphere[mm])]++)] = {th.cell_a, th.cell_b, c[mm]};
    }
  }
  // Wall footprints by closure: the faces of a boundary cell that are not facets lie on its
  // walls, so their vector area is minus the sum of its outward facet areas; its component on
  // each wall's axis is that wall's footprint.
  const std::size_t n = mesh.n_cells();
  std::vector<Vec3> closure(n, Vec3::Zero());
  for (std::size_t t = 0; t < shares.size(); ++t) {
    const Throat& th = geometry.throats[t];
    closure[static_cast<std::size_t>(th.cell_a)] -= shares[t].area_vector;
    closure[static_cast<std::size_t>(th.cell_b)] += shares[t].area_vector;
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (mesh.cell_walls[k] == 0) continue;
    for (int w = 0; w < n_walls; ++w)
      if (mesh.cell_walls[k] & (1u << w))
        op.wall_terms.push_back({static_cast<CellIndex>(k), w, closure[k][wall_axis(w)] * wall_sign(w)});
  }
  return op;
}

void apply_force_operator(const FluidForceOperator& op, std::span<const Real> p, std::vector<Vec3>& sphere_force,
                          std::array<Real, n_walls>& wall_force) {
  const std::size_t n = op.n_spheres();
  sphere_force.resize(n);
  auto sphere = [&](std::size_t i) {
    // Two partial sums, even and odd terms: one would chain all ~20 additions on each other,
    // which set half of this loop's time.
    Vec3 f0 = Vec3::Zero(), f1 = Vec3::Zero();
    auto term = [&](std::int64_t e) {
      const FluidForceOperator::Term& t = op.terms[static_cast<std::size_t>(e)];
      return ((p[static_cast<std::size_t>(t.cell_a)] - p[static_cast<std::size_t>(t.cell_b)]) * t.coefficient).eval();
    };
    auto e = op.first[i];
    for (; e + 1 < op.first[i + 1]; e += 2) {
      f0 += term(e);
      f1 += term(e + 1);
    }
    if (e < op.first[i + 1]) f0 += term(e);
    sphere_force[i] = f0 + f1;
  };
  if (omp_in_parallel()) {
    // Inside a team (the coupled step's two threads): two tasks, taken by whichever thread is
    // free. Each sphere's sum is the same whoever computes it.
#pragma omp taskloop num_tasks(2) default(shared)
    for (std::size_t i = 0; i < n; ++i) sphere(i);
  } else {
    // ~20 terms per sphere: threads only pay for themselves on large samples.
#pragma omp parallel for schedule(static) if (n >= 10000)
    for (std::size_t i = 0; i < n; ++i) sphere(i);
  }
  wall_force.fill(0.0);
  for (const FluidForceOperator::WallTerm& t : op.wall_terms)
    wall_force[static_cast<std::size_t>(t.wall)] += p[static_cast<std::size_t>(t.cell)] * t.area;
}

}  // namespace p2f::pfv
