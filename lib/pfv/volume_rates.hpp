#pragma once
/// \file Rates of change of the cell volumes from the particle and wall velocities
/// (docs/model.md section 7): dV_c/dt = sum_k dV_c/dx_k . v_k + sum_w dV_c/du_w du_w/dt, with the
/// exact derivatives of each cell's volume (tetrahedron, or the region between its spheres and
/// its walls, as in PoreGeometry::volume) in its vertex positions, frozen at the mesh's
/// configuration (the geometry of the coupled cycle is updated at remeshes only).
///
/// Since the cells tile the box, sum_c dV_c/dx_k = 0 for every sphere and sum_c dV_c/du_w is the
/// area of wall w: the rates add up to the box's volume rate whatever the velocities.

#include "particles/particle_set.hpp"
#include "triangulation/pore_mesh.hpp"

#include <array>
#include <span>
#include <vector>

namespace p2f::pfv {

/// Volume gradients of every cell.
struct VolumeRateOperator {
  /// Per cell and vertex slot: dV/dx of the sphere at that slot [m^2], or for a wall slot
  /// dV/du n, u the wall's outward displacement and n its outward normal (dV/dt is then the
  /// sum over the slots of gradient . velocity, a wall's velocity being u' n).
  std::vector<std::array<Vec3, 4>> gradient;
};

/// Derivatives at the mesh's configuration (positions of `spheres`, walls of `mesh.box`).
VolumeRateOperator build_volume_rates(const triangulation::PoreMesh& mesh, const particles::ParticleSet& spheres);

/// dV/dt of every cell [m^3/s] for sphere velocities `velocity` (indexed like the mesh's
/// sphere vertices) and outward wall velocities `wall_velocity`; `rate` is resized to the
/// number of cells. Parallel over cells, independent of the thread count.
void cell_volume_rates(const triangulation::PoreMesh& mesh, const VolumeRateOperator& op,
                       std::span<const Vec3> velocity, const std::array<Real, n_walls>& wall_velocity,
                       std::vector<Real>& rate);

}  // namespace p2f::pfv
