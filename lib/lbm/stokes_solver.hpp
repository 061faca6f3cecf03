#pragma once
/// \file Steady Stokes flow in the pore space of a VoxelGrid by the lattice Boltzmann method
/// (Palabos, D3Q19). Palabos-free interface; the one translation unit that includes Palabos is
/// palabos_stokes.cpp (docs/lbm.md).
///
/// The model: two-relaxation-time (TRT) collision with the linear (Stokes) equilibrium, so the
/// solution has no inertia at any forcing; the "magic" product Lambda = (1/s+ - 1/2)(1/s- - 1/2)
/// fixed (3/16 by default), so the steady solution, and K, do not depend on the lattice
/// viscosity; bounce-back on solid nodes (wall half-way between a solid and a fluid node).
/// The pressure drop dp over the length L is applied as the body force G = dp / L on the fluid
/// (Guo's scheme, the velocity including G/2), with the pressure perturbation p' = 0 on both
/// flow faces: for Stokes flow the same problem as p = dp on the inlet and 0 on the outlet,
/// without the slow build-up of a pressure gradient across the sample.
///
/// Box faces: the lattice has one ghost layer beyond each non-periodic face; after each
/// stream, the populations entering the box through a face are set from the mirror image of
/// the sample in that face (half-way between the last node and the ghost):
///  - slip: the mirror image (a symmetry plane: no normal velocity, no shear stress);
///  - flow: the antisymmetric image f_i -> 2 w_i - f_R(i) (p' = 0 and no tangential velocity,
///    the conditions of a pressure face);
///  - no_slip: ghost nodes are bounce-back nodes (no-slip wall at the box face);
///  - periodic: no ghost layer, Palabos's periodicity.
/// On a mirror face this is exact: the same populations as on the sample mirrored in that face.

#include "lbm/voxel_grid.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace p2f::lbm {

/// What bounds the lattice along an axis (both faces alike).
enum class Face { periodic, slip, no_slip, flow };

struct StokesParams {
  int axis = 2;                         ///< Flow axis (its faces must be Face::flow or periodic).
  std::array<Face, 3> faces{Face::slip, Face::slip, Face::flow};
  Real tau = 1.0;                       ///< Relaxation time of the symmetric moments: nu = (tau - 1/2) / 3.
  Real magic = 3.0 / 16.0;              ///< TRT Lambda.
  Real force = 1e-5;                    ///< Body force per node along the axis [lattice units].
  Real tolerance = 1e-6;                ///< Stop when the flux changes by less than this, relative, per check.
  Real balance_tolerance = 1e-4;        ///< ... and the inlet and outlet fluxes agree to this, relative.
  std::int64_t check_interval = 0;      ///< Steps between checks; 0: chosen from the lattice (docs/lbm.md).
  std::int64_t max_iterations = 2000000;
  bool keep_fields = false;             ///< Fill StokesResult::velocity and pressure (on rank 0).
  /// Called on rank 0 after each check with (iterations, mean velocity U, relative change, flux balance); may be empty.
  std::function<void(std::int64_t, Real, Real, Real)> on_check;
};

/// Outcome of a solve, in lattice units (h = 1, time step 1, density 1).
struct StokesResult {
  Real K = 0;                     ///< nu U / G [h^2]: the permeability over h^2.
  Real superficial_velocity = 0;  ///< U: mean of the velocity component over all nodes of the box.
  Real flux_in = 0;               ///< Mean velocity component over the first layer of nodes.
  Real flux_out = 0;              ///< ... and over the last layer.
  Real flux_balance = 0;          ///< |flux_in - flux_out| / U [-].
  Real relative_change = 0;       ///< |U_k - U_{k-1}| / U_k over the last check interval [-].
  Real viscosity = 0;             ///< Lattice viscosity nu.
  std::int64_t iterations = 0;
  std::int64_t check_interval = 0;
  bool converged = false;
  int ranks = 1;                  ///< MPI processes that shared the lattice.
  Real seconds = 0;               ///< Wall time of the iterations (set-up included).
  Real mlups = 0;                 ///< Million node updates per second over all nodes.
  /// With keep_fields, on rank 0: the velocity (3 per node, physical velocity including G/2) and
  /// the pressure perturbation p' = (rho - 1) / 3 on each node, grid index order; 0 on solids.
  std::vector<Real> velocity;
  std::vector<Real> pressure;
};

/// Runs the lattice to steady state. RunError on numerical trouble (a non-finite or growing
/// flux), with the iteration. Collective over MPI_COMM_WORLD: every rank calls it with the
/// same grid and parameters.
StokesResult solve_stokes(const VoxelGrid& grid, const StokesParams& params);

/// Starts MPI when nobody has (finalised at exit) and hands MPI_COMM_WORLD to Palabos. Safe to
/// call more than once.
void start_parallel_runtime();
/// This process's rank and the number of ranks (after start_parallel_runtime; 0 and 1 before).
int world_rank();
int world_size();
/// "Palabos 1.5 (MPI, D3Q19, TRT)".
std::string palabos_summary();

}  // namespace p2f::lbm
