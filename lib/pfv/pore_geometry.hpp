#pragma once
/// \file Pore geometry of a mesh (docs/model.md section 3): power centres, cell and void
/// volumes, throat areas, hydraulic radii, lengths and conductances.
///
/// Boundary cells are bounded by the wall plane, not by the huge wall sphere: each wall vertex
/// stands for the orthogonal projections of the cell's sphere centres onto that wall, so a cell
/// with one wall is the prism between its sphere triangle and the wall, one with two walls the
/// region between a segment and the box edge, one with three the box between a centre and the
/// corner. Its power centre is the limit, as the wall sphere grows, of the weighted
/// circumcentre: the point of the wall plane(s) with equal power to the cell's spheres.

#include "particles/particle_set.hpp"
#include "pfv/flow_params.hpp"
#include "triangulation/pore_mesh.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace p2f::pfv {

using triangulation::CellIndex;
using triangulation::PoreMesh;

/// One throat: the facet between two cells.
struct Throat {
  CellIndex cell_a = 0, cell_b = 0;  ///< The two cells (cell_a < cell_b).
  Real fluid_area = 0;               ///< A_f: facet area minus the sphere discs in it [m^2].
  Real hydraulic_radius = 0;         ///< R_h = pore volume / wetted surface of the throat [m].
  Real length = 0;                   ///< L = distance between the two power centres [m].
  Real conductance = 0;              ///< g = A_f R_h^2 / (2 mu L) x factor [m^3/(Pa s)].
  std::int8_t n_wall_vertices = 0;   ///< Walls among the facet's three vertices.
  bool merged = false;               ///< Its two cells form one pore (see PoreGeometry).
};

/// What the fluid-force operator needs of a throat (docs/model.md section 6).
struct ThroatShares {
  Vec3 area_vector = Vec3::Zero();           ///< Vector area of the facet polygon [m^2] (from cell_a to cell_b).
  std::array<std::int32_t, 3> sphere{-1, -1, -1};  ///< Spheres of the facet.
  std::array<Real, 3> disc{};                ///< A_k: sphere k's disc inside the polygon [m^2].
  std::array<Real, 3> wetted{};              ///< S_k: sphere k's surface inside the throat region [m^2].
  int n_spheres = 0;
};

/// Throats conducting more than this multiple of the median conductance merge their cells
/// (short circuits; see PoreGeometry::n_short_circuits).
inline constexpr Real short_circuit_ratio = 1e6;
/// Throats conducting less than this times the median conductance are closed (conductance 0,
/// counted): the flux through one is below 1e-12 of a typical throat's, far under the
/// solvers' resolution, and a cluster of cells held only by such throats (deep overlaps cut
/// them to slivers) would make the pressure matrix numerically singular.
inline constexpr Real negligible_conductance_ratio = 1e-12;

/// Geometry of every cell and throat of a mesh.
struct PoreGeometry {
  std::vector<Vec3> power_centre;  ///< Per cell [m].
  std::vector<Real> volume;        ///< Per cell, tetrahedron or boundary prism [m^3].
  std::vector<Real> void_volume;   ///< Per cell, volume minus the sphere sectors [m^3].
  std::vector<Real> wetted_area;   ///< Per cell, sphere surface inside the cell [m^2].
  std::vector<Throat> throats;
  /// Cells merged with a neighbour because their power centres coincide (co-spherical
  /// configurations such as lattices) or because the throat between them is a short circuit:
  /// pore_of_cell[k] is the representative of cell k's pore.
  std::vector<CellIndex> pore_of_cell;
  std::int64_t n_merged_throats = 0;   ///< Throats whose two cells were merged (all causes).
  /// Of those, throats with conductance > short_circuit_ratio x the median: their pressure
  /// drop is ~1e-6 of a typical one, and keeping them would spread the conductances over
  /// more decades than the solvers resolve well.
  std::int64_t n_short_circuits = 0;
  std::int64_t n_blocked_throats = 0;  ///< Throats closed by overlapping discs (A_f <= 0).
  std::int64_t n_negligible_throats = 0;  ///< Throats closed below negligible_conductance_ratio x the median.
  std::int64_t n_negative_void = 0;    ///< Cells whose sectors exceed their volume.

  /// One-line summary of the counts.
  std::string summary() const;
};

/// Computes the pore geometry. Throws RunError naming the cell for geometry the model cannot
/// represent (a cell touching two opposite walls: the box is thinner than one pore).
/// `shares`, when given, receives one ThroatShares per throat (for build_force_operator).
PoreGeometry compute_pore_geometry(const PoreMesh& mesh, const particles::ParticleSet& spheres,
                                   const FlowParams& params, std::vector<ThroatShares>* shares = nullptr);

}  // namespace p2f::pfv
