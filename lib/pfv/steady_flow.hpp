#pragma once
/// \file Steady pore pressure field (docs/MODEL.md section 4): sum_j g_ij (p_i - p_j) = 0 in
/// every pore, an imposed pressure or no flux on each box face.
///
/// The unknowns are the pores (cells merged where their power centres coincide). For one mesh
/// every boundary-condition set gives a matrix of the same sparsity pattern: imposed-pressure
/// pores and pores of clusters without any imposed pressure keep a (scaled) identity row, so
/// the ordering and symbolic factorisation are computed once and reused by every solve (three
/// axes of `perm --axis all`, or a new set of pressures).

#include "linalg/spd_solver.hpp"
#include "pfv/pore_geometry.hpp"

#include <array>
#include <memory>
#include <vector>

namespace p2f::pfv {

/// Condition on one box face.
struct FaceCondition {
  bool imposed_pressure = false;  ///< false: no flux through the face.
  Real pressure = 0.0;            ///< Imposed pressure [Pa] when imposed_pressure.
};

/// Conditions on the six faces, indexed by triangulation::Wall.
using BoundaryConditions = std::array<FaceCondition, triangulation::n_walls>;

/// Pressure field and fluxes of a steady solve.
struct FlowSolution {
  std::vector<Real> cell_pressure;     ///< Per cell [Pa]; 0 in isolated cells.
  std::vector<std::uint8_t> isolated;  ///< Per cell: 1 when its cluster has no imposed pressure.
  std::vector<Real> throat_flux;       ///< Per throat, from cell_a to cell_b [m^3/s].
  /// Net flow into the domain through each face [m^3/s] (positive in, negative out).
  std::array<Real, triangulation::n_walls> face_inflow{};
  std::int64_t n_unknowns = 0;         ///< Size of the linear system.
  std::int64_t n_isolated_cells = 0;   ///< Cells without a path to an imposed pressure.
  Real isolated_void_volume = 0.0;     ///< Their void volume [m^3].
  linalg::SolveReport solver;          ///< Solver outcome and timings.
  double assemble_s = 0.0;             ///< Time to assemble the system [s].
  double flux_s = 0.0;                 ///< Time to compute the fluxes [s].
};

/// Assembles and solves the steady pressure problem on one mesh, for as many boundary
/// conditions as needed.
class SteadyFlow {
 public:
  /// Keeps references to `mesh` and `geometry` (they must outlive this object).
  SteadyFlow(const triangulation::PoreMesh& mesh, const PoreGeometry& geometry,
             const linalg::SolverParams& solver);
  ~SteadyFlow();
  SteadyFlow(const SteadyFlow&) = delete;
  SteadyFlow& operator=(const SteadyFlow&) = delete;

  /// Solves for `bc`. Throws RunError when no face has an imposed pressure, when a pore
  /// touches two faces with different imposed pressures, or when the solver fails (with its
  /// status message).
  FlowSolution solve(const BoundaryConditions& bc);
  /// Number of pores (unknowns of every system).
  std::int64_t n_pores() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace p2f::pfv
