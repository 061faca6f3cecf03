#pragma once
/// \file Pore pressure field (docs/model.md section 4): in every pore
///   sum_j g_ij (p_i - p_j) + (beta_i / dt) (p_i - p_i_old) = -dV_i/dt,
/// an imposed pressure or no flux on each box face. Steady flow has no source and no storage;
/// a transient step of the coupled cycle gives the pores' volume rates dV_i/dt (from the
/// particle velocities) and, for a compressible fluid of bulk modulus K_f, the storage
/// beta_i = V_void,i / K_f with the previous pressures.
///
/// The unknowns are the pores (cells merged where their power centres coincide). For one mesh
/// every condition gives a matrix of the same sparsity pattern: imposed-pressure pores and pores
/// of clusters without any imposed pressure (or storage) keep a (scaled) identity row, so the
/// ordering and symbolic factorisation are computed once per mesh; the numeric factorisation is
/// redone only when the set of imposed faces, the bulk modulus or dt changes, so consecutive
/// steps of a coupled run cost one back-substitution each.

#include "core/state_fields.hpp"
#include "linalg/spd_solver.hpp"
#include "pfv/flow_params.hpp"
#include "pfv/pore_geometry.hpp"

#include <array>
#include <memory>
#include <span>
#include <vector>

namespace p2f::pfv {


/// Source and storage terms of a transient solve.
struct TransientTerms {
  /// Per cell: rate of change of the cell volume dV/dt [m^3/s] (a shrinking pore expels
  /// -dV/dt). Empty: no source.
  std::span<const Real> volume_rate;
  /// Bulk modulus of the fluid [Pa]; 0: incompressible (no storage term).
  Real bulk_modulus = 0.0;
  /// Time step of the storage term [s], > 0 when bulk_modulus > 0.
  Real dt = 0.0;
  /// Per cell: pressure at the previous step [Pa], when bulk_modulus > 0.
  std::span<const Real> previous_pressure;
  /// Compute the flux of every throat (output frames); the face flows are always computed.
  bool throat_fluxes = false;
};

/// Pressure field and fluxes of a solve.
struct FlowSolution {
  std::vector<Real> cell_pressure;     ///< Per cell [Pa]; 0 in isolated cells.
  std::vector<std::uint8_t> isolated;  ///< Per cell: 1 when its cluster has no imposed pressure.
  std::vector<Real> throat_flux;       ///< Per throat, from cell_a to cell_b [m^3/s] (when asked).
  /// Net flow into the domain through each face [m^3/s] (positive in, negative out).
  std::array<Real, triangulation::n_walls> face_inflow{};
  std::int64_t n_unknowns = 0;         ///< Size of the linear system.
  std::int64_t n_isolated_cells = 0;   ///< Cells without a path to an imposed pressure.
  Real isolated_void_volume = 0.0;     ///< Their void volume [m^3].
  /// Mass balance of the pores solved for [m^3/s]: the net inflow through the faces equals the
  /// volume rate of those pores plus the storage rate (compressible fluid).
  Real net_inflow = 0.0;               ///< Sum of face_inflow.
  Real volume_rate = 0.0;              ///< Sum of dV/dt over the pores solved for.
  Real storage_rate = 0.0;             ///< Sum of beta (p - p_old) / dt over them.
  /// Sum of dV/dt over isolated pores (incompressible: their volume change has nowhere to go
  /// and is left out of the solve; nonzero means the run violates mass there, see log).
  Real isolated_volume_rate = 0.0;
  /// |net_inflow - volume_rate - storage_rate| / (sum of |flows| through the pores' links and
  /// faces): round-off when the solver converged.
  Real mass_balance_error = 0.0;
  bool refactorised = false;           ///< This solve computed a new numeric factorisation.
  linalg::SolveReport solver;          ///< Solver outcome and timings.
  double assemble_s = 0.0;             ///< Time to assemble the system [s].
  double flux_s = 0.0;                 ///< Time to compute the fluxes [s].
};

/// A solution's state (for checkpoints): everything but the solver report and the timings.
template <class Self, class V>
  requires state::Of<Self, FlowSolution>
void describe(Self& f, V& v) {
  using state::Per;
  v.field("cell_pressure", f.cell_pressure, "Pa", Per::any);
  v.field("isolated", f.isolated, "1", Per::any);
  v.field("throat_flux", f.throat_flux, "m^3/s", Per::any);
  v.field("face_inflow", f.face_inflow, "m^3/s");
  v.field("n_unknowns", f.n_unknowns, "1");
  v.field("n_isolated_cells", f.n_isolated_cells, "1");
  v.field("isolated_void_volume", f.isolated_void_volume, "m^3");
  v.field("net_inflow", f.net_inflow, "m^3/s");
  v.field("volume_rate", f.volume_rate, "m^3/s");
  v.field("storage_rate", f.storage_rate, "m^3/s");
  v.field("isolated_volume_rate", f.isolated_volume_rate, "m^3/s");
  v.field("mass_balance_error", f.mass_balance_error, "1");
  v.field("refactorised", f.refactorised, "1");
}

/// Assembles and solves the pressure problem on one mesh, for as many conditions and steps as
/// needed.
class PoreFlow {
 public:
  /// Keeps references to `mesh` and `geometry` (they must outlive this object).
  PoreFlow(const triangulation::PoreMesh& mesh, const PoreGeometry& geometry,
           const linalg::SolverParams& solver);
  ~PoreFlow();
  PoreFlow(const PoreFlow&) = delete;
  PoreFlow& operator=(const PoreFlow&) = delete;

  /// Steady solve for `bc` with the throat fluxes. Throws RunError when no face has an imposed
  /// pressure, when a pore touches two faces with different imposed pressures, or when the
  /// solver fails (with its status message).
  FlowSolution solve(const BoundaryConditions& bc);
  /// Transient solve. Same errors; InputError-free: terms of the wrong size throw RunError.
  /// Incompressible without any imposed pressure is refused (singular system).
  FlowSolution solve(const BoundaryConditions& bc, const TransientTerms& terms);
  /// Number of pores (unknowns of every system).
  std::int64_t n_pores() const;
  /// The last solve's unknowns, the initial guess of an iterative backend's next solve (empty
  /// before the first solve); set_warm_start() puts it back, so that a restarted run repeats
  /// an iterative solve exactly.
  std::vector<Real> warm_start() const;
  void set_warm_start(const std::vector<Real>& x);
  /// Dense pore index of every cell (cells merged into one pore share it).
  const std::vector<std::int32_t>& pore_of_cell() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace p2f::pfv
