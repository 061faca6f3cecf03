#pragma once
/// \file Permeability of a packing from the lattice-Boltzmann reference model: the same box,
/// faces and pressure drop as pfv::measure_permeability, K = nu U / G h^2 (docs/lbm.md).

#include "core/progress.hpp"
#include "core/timer.hpp"
#include "lbm/stokes_solver.hpp"
#include "lbm/voxel_grid.hpp"
#include "particles/packing.hpp"
#include "pfv/flow_params.hpp"
#include "pfv/permeability.hpp"

#include <vector>

namespace p2f::lbm {

/// Lateral walls of the permeameter (the faces not crossed by the flow).
enum class Walls { slip, no_slip };

struct LbmOptions {
  Real resolution = 8;          ///< Lattice nodes per smallest sphere diameter.
  Walls walls = Walls::slip;
  bool periodic = false;        ///< All faces periodic (a periodic cell); walls then unused.
  Real tau = 0.8;               ///< Lattice relaxation time (K does not depend on it).
  Real tolerance = 1e-6;        ///< Relative change of the flux per check at convergence.
  Real balance_tolerance = 1e-4;///< Inlet/outlet flux balance at convergence.
  std::int64_t max_iterations = 2000000;
  std::int64_t max_nodes = 200000000;  ///< Refuse larger lattices (about 40 GB).
  bool keep_fields = false;     ///< Keep velocity and pressure for output files.
};

struct LbmAxis {
  int axis = 2;
  Real K = 0;                       ///< [m^2]
  Real K_star = 0;                  ///< K / D*^2 [-] (D* of the packing itself).
  Real hydraulic_conductivity = 0;  ///< K rho g / mu [m/s].
  Real inflow = 0;                  ///< Q through the first layer of nodes [m^3/s] (> 0).
  Real outflow = 0;                 ///< ... and through the last, negative as in PFV [m^3/s].
  StokesResult solve;               ///< Lattice-unit results, iterations, convergence.
  std::int64_t dead_nodes = 0;      ///< Fluid nodes of closed pockets (no path between the faces), made solid.
  std::vector<Real> pressure;       ///< With keep_fields: p = dp (1 - s / L) + p' [Pa] per node.
  std::vector<Real> velocity;       ///< With keep_fields: [m/s], 3 per node.
};

struct LbmPermeabilityReport {
  pfv::PackingMeasures measures;    ///< Exact sphere-box measures (as PFV).
  std::vector<pfv::Estimate> estimates;
  VoxelGrid grid;                   ///< The lattice and its solid nodes.
  Real lattice_porosity = 0;        ///< Fluid nodes over all nodes.
  Real resolution = 0;              ///< Nodes per smallest diameter, d_min / h (h fitted to the box).
  Real box_mismatch = 0;            ///< Largest |n h - L| / L over the three edges.
  std::vector<LbmAxis> axes;
  PhaseTimes times;                 ///< voxelise, lattice (per axis summed) [s].
};

/// Voxelises the packing once, then one lattice solve per axis of `permeameter`. Collective
/// over MPI (every rank calls it); reports are complete on every rank, fields on rank 0.
LbmPermeabilityReport measure_permeability_lbm(const particles::Packing& packing, const pfv::FlowParams& flow,
                                               const pfv::PermeameterParams& permeameter, const LbmOptions& options,
                                               Progress* progress = nullptr);

}  // namespace p2f::lbm
