#include "lbm/voxel_grid.hpp"

#include "core/error.hpp"
#include "core/memory.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>

namespace p2f::lbm {

Real VoxelGrid::porosity() const {
  if (solid.empty()) return 0;
  const auto n_solid = std::count(solid.begin(), solid.end(), std::uint8_t{1});
  return 1.0 - static_cast<Real>(n_solid) / static_cast<Real>(solid.size());
}

Real VoxelGrid::box_mismatch(const Box& box) const {
  Real m = 0;
  const Vec3 L = box.size();
  for (int a = 0; a < 3; ++a) m = std::max(m, std::abs(static_cast<Real>(n[a]) * h - L[a]) / L[a]);
  return m;
}

Vec3 VoxelGrid::extent() const {
  return Vec3(static_cast<Real>(n[0]) * h, static_cast<Real>(n[1]) * h, static_cast<Real>(n[2]) * h);
}

VoxelGrid make_grid(const particles::Packing& packing, Real resolution, std::int64_t max_nodes) {
  if (!(resolution >= 2) || !std::isfinite(resolution))
    throw input_error({}, "--resolution", fmt::format("{}", resolution),
                      "must be at least 2 lattice nodes per smallest sphere diameter");
  const auto& radius = packing.spheres.radius;
  if (radius.empty()) throw input_error({}, "packing", "0 spheres", "the lattice model needs at least one sphere");
  const Real d_min = 2 * *std::min_element(radius.begin(), radius.end());
  if (!(d_min > 0)) throw input_error({}, "packing", fmt::format("{}", d_min), "smallest sphere diameter must be > 0");
  VoxelGrid g;
  const Real h0 = d_min / resolution;
  const Vec3 L = packing.box.size();
  const Vec3 centre = 0.5 * (packing.box.lo + packing.box.hi);
  // The lattice must cover the box exactly: a lattice face h/2 inside or outside a wall removes or
  // adds a layer of the wall's high-porosity fluid, which moves K by several per cent (a slip
  // wall's fluid layer is an open channel). So h is adjusted from d_min / R to fit n h to every
  // edge as closely as one h can: exactly on a cube, within the rounding of n on a long box.
  double lo_ratio = 1e300, hi_ratio = 0;
  for (int a = 0; a < 3; ++a) {
    g.n[a] = std::max<std::int64_t>(1, std::llround(L[a] / h0));
    lo_ratio = std::min(lo_ratio, static_cast<double>(g.n[a]) / L[a]);
    hi_ratio = std::max(hi_ratio, static_cast<double>(g.n[a]) / L[a]);
  }
  g.h = 2.0 / (lo_ratio + hi_ratio);
  double total = 1;
  for (int a = 0; a < 3; ++a) {
    total *= static_cast<double>(g.n[a]);
    g.origin[a] = centre[a] - 0.5 * static_cast<Real>(g.n[a]) * g.h;
  }
  if (total > static_cast<double>(max_nodes))
    throw input_error({}, "--resolution", fmt::format("{}", resolution),
                      fmt::format("gives {} x {} x {} = {:.3g} lattice nodes, above the limit of {:.3g} "
                                  "(about {:.0f} GB); lower the resolution",
                                  g.n[0], g.n[1], g.n[2], total, static_cast<double>(max_nodes),
                                  static_cast<double>(max_nodes) * 200e-9));
  // Palabos's D3Q19 lattice with the fields beside it takes about 200 bytes a node.
  check_fits_in_memory(fmt::format("--resolution {}: the lattice of {} x {} x {} nodes", resolution, g.n[0],
                                   g.n[1], g.n[2]),
                       static_cast<std::uint64_t>(total), 200);
  return g;
}

void voxelise(const particles::Packing& packing, const std::array<bool, 3>& periodic, VoxelGrid& g) {
  g.solid.assign(static_cast<std::size_t>(g.size()), 0);
  const auto& s = packing.spheres;
  const Vec3 L = packing.box.size();
  for (std::size_t p = 0; p < s.n(); ++p) {
    const Vec3 c0 = s.position[p];
    const Real r = s.radius[p];
    // Images: along a periodic axis, the copies shifted by +-L that reach into the box.
    std::array<std::vector<Real>, 3> shifts;
    for (int a = 0; a < 3; ++a) {
      shifts[a].push_back(0);
      if (periodic[a]) {
        if (c0[a] - r < packing.box.lo[a]) shifts[a].push_back(L[a]);
        if (c0[a] + r > packing.box.hi[a]) shifts[a].push_back(-L[a]);
      }
    }
    for (Real sx : shifts[0])
      for (Real sy : shifts[1])
        for (Real sz : shifts[2]) {
          const Vec3 c = c0 + Vec3(sx, sy, sz);
          std::array<std::int64_t, 3> lo{}, hi{};
          bool empty = false;
          for (int a = 0; a < 3; ++a) {
            // Nodes whose centre (i + 1/2) h lies within [c - r, c + r].
            lo[a] = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil((c[a] - r - g.origin[a]) / g.h - 0.5)));
            hi[a] = std::min<std::int64_t>(g.n[a] - 1,
                                           static_cast<std::int64_t>(std::floor((c[a] + r - g.origin[a]) / g.h - 0.5)));
            if (lo[a] > hi[a]) empty = true;
          }
          if (empty) continue;
          const Real r2 = r * r;
          for (std::int64_t k = lo[2]; k <= hi[2]; ++k) {
            const Real dz = g.origin[2] + (static_cast<Real>(k) + 0.5) * g.h - c[2];
            for (std::int64_t j = lo[1]; j <= hi[1]; ++j) {
              const Real dy = g.origin[1] + (static_cast<Real>(j) + 0.5) * g.h - c[1];
              const Real d2yz = dy * dy + dz * dz;
              if (d2yz > r2) continue;
              for (std::int64_t i = lo[0]; i <= hi[0]; ++i) {
                const Real dx = g.origin[0] + (static_cast<Real>(i) + 0.5) * g.h - c[0];
                if (dx * dx + d2yz <= r2) g.solid[static_cast<std::size_t>(g.index(i, j, k))] = 1;
              }
            }
          }
        }
  }
}

std::int64_t fill_dead_pockets(VoxelGrid& g, int axis, const std::array<bool, 3>& periodic) {
  const std::int64_t total = g.size();
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(total), 0);
  std::vector<std::int64_t> stack;
  std::int64_t n_filled = 0;
  std::vector<std::int64_t> members;
  for (std::int64_t start = 0; start < total; ++start) {
    if (g.solid[static_cast<std::size_t>(start)] || seen[static_cast<std::size_t>(start)]) continue;
    bool low = false, high = false;
    members.clear();
    stack.assign(1, start);
    seen[static_cast<std::size_t>(start)] = 1;
    while (!stack.empty()) {
      const std::int64_t k = stack.back();
      stack.pop_back();
      members.push_back(k);
      const std::int64_t ijk[3] = {k % g.n[0], (k / g.n[0]) % g.n[1], k / (g.n[0] * g.n[1])};
      if (ijk[axis] == 0) low = true;
      if (ijk[axis] == g.n[axis] - 1) high = true;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const int m = std::abs(dx) + std::abs(dy) + std::abs(dz);
            if (m == 0 || m == 3) continue;  // D3Q19: no rest link, no body diagonals
            std::int64_t q[3] = {ijk[0] + dx, ijk[1] + dy, ijk[2] + dz};
            bool out = false;
            for (int a = 0; a < 3; ++a) {
              if (q[a] >= 0 && q[a] < g.n[a]) continue;
              if (periodic[a]) q[a] = (q[a] + g.n[a]) % g.n[a];
              else out = true;
            }
            if (out) continue;
            const auto nk = static_cast<std::size_t>(g.index(q[0], q[1], q[2]));
            if (g.solid[nk] || seen[nk]) continue;
            seen[nk] = 1;
            stack.push_back(static_cast<std::int64_t>(nk));
          }
    }
    if (!(low && high)) {
      for (std::int64_t k : members) g.solid[static_cast<std::size_t>(k)] = 1;
      n_filled += static_cast<std::int64_t>(members.size());
    }
  }
  return n_filled;
}

}  // namespace p2f::lbm
