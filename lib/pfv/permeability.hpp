#pragma once
/// \file Permeability of a packing (docs/model.md section 5): permeameter along an axis,
/// K = mu Q L / (S dp), K* = K / D*^2, and the empirical estimates of eq. 8-10.

#include "linalg/spd_solver.hpp"
#include "particles/packing.hpp"
#include "core/progress.hpp"
#include "core/timer.hpp"
#include "pfv/pore_flow.hpp"
#include "pfv/permeameter_params.hpp"
#include "pfv/permeability_tensor.hpp"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace p2f::pfv {


/// Geometric measures of the packing itself (exact sphere-box intersections, not the mesh).
struct PackingMeasures {
  std::int64_t n_spheres = 0;
  Real box_volume = 0;       ///< [m^3]
  Real void_volume = 0;      ///< Box volume minus the solid inside it [m^3].
  Real wetted_area = 0;      ///< Sphere surface inside the box [m^2].
  Real porosity = 0;         ///< n [-]
  Real d_star = 0;           ///< D* = void volume / wetted surface [m].
  Real d10 = 0;              ///< Diameter 10 % finer by mass [m].
  Real specific_surface = 0; ///< S_v: grain surface per solid volume [1/m].
  Real sauter_diameter = 0;  ///< 6 / S_v [m].
};

/// Computes the packing's measures.
PackingMeasures measure_packing(const particles::Packing& packing);

/// An estimate of K [m^2] and K* [-].
struct Estimate {
  std::string name;
  Real K = 0;
  Real K_star = 0;
};

/// Schlichter, Terzaghi-Peck (C = 8.4e-3; 6.1e-3 and 10.7e-3 bound it), Kozeny-Carman
/// (eq. 8-10) and the van der Hoef et al. (2005) lattice-Boltzmann correlation with the Sauter
/// diameter. K* uses the packing's own D*.
std::vector<Estimate> empirical_estimates(const PackingMeasures& m);

/// Permeability along one axis.
struct AxisPermeability {
  int axis = 2;
  Real K = 0;                ///< Intrinsic permeability [m^2].
  Real K_star = 0;           ///< K / D*^2 [-].
  Real hydraulic_conductivity = 0;  ///< k = K rho g / mu [m/s].
  Real inflow = 0;           ///< Q_in through the min face [m^3/s] (> 0).
  Real outflow = 0;          ///< Q_out through the max face [m^3/s] (< 0).
  Real mass_balance = 0;     ///< |Q_in + Q_out| / |Q_in| [-].
  FlowSolution flow;         ///< Pressures, throat fluxes, solver report.
};

/// Boundary conditions of a permeameter along `axis`: p_in = dp on the min face, 0 on the max
/// face, no flux on the four others.
BoundaryConditions permeameter_conditions(int axis, Real pressure_drop);

/// K along one axis from a solved flow: K = mu Q L / (S dp), Q the mean of Q_in and -Q_out.
AxisPermeability permeability_from_flow(FlowSolution flow, int axis, const Box& box,
                                        const FlowParams& flow_params, const PermeameterParams& params,
                                        const PackingMeasures& measures);

/// Everything `pore2field perm` reports.
struct PermeabilityReport {
  Box box;                        ///< The sample's box [m].
  bool box_inferred = false;      ///< It is the spheres' bounding box (no box in the file).
  PackingMeasures measures;
  std::vector<Estimate> estimates;
  std::vector<AxisPermeability> axes;
  std::int64_t n_hidden_spheres = 0;
  std::int64_t n_cells = 0;
  std::int64_t n_pores = 0;       ///< Cells merged where power centres coincide.
  std::int64_t n_throats = 0;
  std::string geometry_summary;   ///< Merged, blocked and degenerate counts.
  bool periodic = false;          ///< A periodic cell (the pressure jumps of a mean gradient).
  /// The tensor: asked for (walled: the diagonal) or periodic (all nine components).
  std::optional<PermeabilityTensor> tensor;
  PhaseTimes times;               ///< triangulate, geometry, assemble, analyse, factorise, solve, fluxes [s].
  PoreGeometry geometry;          ///< Kept for output files.
  triangulation::PoreMesh mesh;   ///< Kept for output files.
  /// The spheres the mesh's vertices refer to when they are not the packing's: the k^3 copies
  /// of a periodic cell too small for CGAL (empty otherwise).
  particles::ParticleSet mesh_spheres;
};

/// The whole permeameter: triangulation, pore geometry, one pressure solve per axis (one mesh,
/// one sparsity pattern, one symbolic analysis), K, K*, estimates, timings. A periodic packing
/// (all three axes) gets the periodic problem instead: one factorisation, three solves, the
/// full tensor (permeability_tensor.hpp); the axes asked for are its diagonal. `progress`, when
/// given, counts the phases: triangulation, geometry, then one solve per axis (2 + axes).
PermeabilityReport measure_permeability(const particles::Packing& packing, const FlowParams& flow,
                                        const PermeameterParams& permeameter,
                                        const linalg::SolverParams& solver, Progress* progress = nullptr);

/// "axis x:" and the rows K, K*, hydraulic conductivity, Q_in / Q_out (the PFV and LBM reports).
std::string axis_text(int axis, Real K, Real K_star, Real conductivity, Real q_in, Real q_out);

/// The estimates table, "<model>/estimate" against `K_model` (the PFV and LBM reports).
std::string estimates_text(const std::string& model, const std::vector<Estimate>& estimates, double K_model);

/// The tensor as text: its rows; for a full one also the asymmetry, eigenvalues and principal
/// directions.
std::string tensor_text(const PermeabilityTensor& t);

/// The measurement as text (the perm command and the permeameter stage print the same):
/// counts, porosity, D*, d10 and Sauter diameter; per axis K, K*, k, Q_in / Q_out, mass
/// balance, solver, isolated cells; the estimates table; the geometry's counts.
std::string report_text(const PermeabilityReport& r);

/// Warns (log) where the result needs care: isolated cells, a mass balance above 1e-8, and the
/// packings where the pore-throat model is known to be wrong by more than its usual 10-20 %
/// (loose ones, above porosity 0.5; strongly bimodal ones, size ratio 8 or more).
void warn_about(const particles::Packing& packing, const PermeabilityReport& r);

}  // namespace p2f::pfv
