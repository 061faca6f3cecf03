#pragma once
/// \file The pore space of a packing on a regular lattice: each node is solid when its centre
/// lies inside (or on) a sphere, fluid otherwise. Palabos-free.

#include "core/types.hpp"
#include "particles/packing.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace p2f::lbm {

/// Nodes of a cubic lattice laid over a box: node (i, j, k) has its centre at
/// origin + ((i + 1/2) h, (j + 1/2) h, (k + 1/2) h), i < n[0], j < n[1], k < n[2].
struct VoxelGrid {
  std::array<std::int64_t, 3> n{0, 0, 0};  ///< Nodes per axis.
  Real h = 0;                              ///< Node spacing [m].
  Vec3 origin = Vec3::Zero();              ///< Corner of the lattice [m].
  std::vector<std::uint8_t> solid;         ///< 1 inside a sphere; index i + n0 (j + n1 k).

  std::int64_t size() const { return n[0] * n[1] * n[2]; }
  std::int64_t index(std::int64_t i, std::int64_t j, std::int64_t k) const { return i + n[0] * (j + n[1] * k); }
  /// Fluid nodes over all nodes [-].
  Real porosity() const;
  /// Edge lengths of the lattice, n h [m].
  Vec3 extent() const;
  /// Largest relative difference between a lattice edge n h and the box edge [-].
  Real box_mismatch(const Box& box) const;
};

/// The lattice over the packing's box for about `resolution` nodes per smallest sphere
/// diameter: n = round(L / h0) nodes per axis (at least 1) with h0 = d_min / resolution, then
/// one h that fits n h to the three edges as closely as possible (exactly on a cubic box; the
/// reported resolution is d_min / h), the lattice centred on the box. InputError when resolution < 2 or when the
/// lattice would exceed `max_nodes`.
VoxelGrid make_grid(const particles::Packing& packing, Real resolution, std::int64_t max_nodes);

/// Marks the nodes whose centre is inside a sphere (|x - c| <= r, exact in double). Along the
/// axes flagged `periodic` the spheres' images across the box faces are marked too.
void voxelise(const particles::Packing& packing, const std::array<bool, 3>& periodic, VoxelGrid& grid);

/// Fluid nodes that no lattice link path (the 18 neighbours of D3Q19, across the periodic
/// faces too) joins to both faces of `axis` become solid: closed pockets carry no flux, and in a
/// closed pocket the lattice keeps undamped acoustic modes that stop the flux from converging.
/// Returns the number of fluid nodes turned solid.
std::int64_t fill_dead_pockets(VoxelGrid& grid, int axis, const std::array<bool, 3>& periodic);

}  // namespace p2f::lbm
