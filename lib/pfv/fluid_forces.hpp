#pragma once
/// \file Fluid forces on the spheres and the walls from a pore pressure field (docs/model.md
/// section 6, eq. 6 of the paper).
///
/// Each throat with pressure drop dp = p_a - p_b pushes each sphere k of its facet along the
/// facet's unit normal n (from cell a to cell b) with
///   dp (A_k + A_f S_k / S_t) n:
/// A_k the sphere's disc in the facet (pressure part), A_f S_k / S_t its share of the throat's
/// viscous drag dp A_f (S_k its wetted surface in the throat, S_t the throat's). The two parts of
/// a throat add up to dp times the facet area, so the forces on the spheres plus the pressures on
/// the walls (p of each boundary cell times its footprint on the wall) balance exactly (the
/// cells tile the box): in a permeameter the grains and lateral walls carry dp x S.
/// The operator is linear in the pressures and built once per mesh; a uniform pressure gives
/// exactly zero force on every sphere (only pressure differences enter).

#include "pfv/pore_geometry.hpp"

#include <array>
#include <span>
#include <vector>

namespace p2f::pfv {

/// Options of the force model.
struct FluidForceParams {
  /// Include the viscous part A_f S_k / S_t; false keeps the pressure part A_k only.
  bool viscous = true;
};

/// The cached operator of one mesh.
struct FluidForceOperator {
  /// One term of a sphere's force: (p[cell_a] - p[cell_b]) coefficient.
  struct Term {
    CellIndex cell_a, cell_b;
    Vec3 coefficient;  ///< [m^2]
  };
  /// Terms of sphere i: terms[first[i] .. first[i+1]), in throat order.
  std::vector<std::int64_t> first;
  std::vector<Term> terms;
  /// One boundary cell's footprint on a wall: the wall's outward normal force is the sum of
  /// p[cell] area.
  struct WallTerm {
    CellIndex cell;
    std::int32_t wall;
    Real area;  ///< [m^2]
  };
  std::vector<WallTerm> wall_terms;
  std::size_t n_spheres() const { return first.empty() ? 0 : first.size() - 1; }
};

/// The force per unit pressure drop on each sphere of a throat's facet (the operator's
/// coefficients): (A_k + A_f S_k / S_t) n, or A_k n without the viscous part. Inline: the
/// operator's build inlines it, so its rounding is what it was before it was shared.
inline std::array<Vec3, 3> throat_force_coefficients(const ThroatShares& s, const FluidForceParams& params = {}) {
  const Real area = s.area_vector.norm();
  const Vec3 n = area > 0 ? Vec3(s.area_vector / area) : Vec3::Zero();
  Real discs = 0, wetted = 0;
  for (int m = 0; m < s.n_spheres; ++m) {
    discs += s.disc[static_cast<std::size_t>(m)];
    wetted += s.wetted[static_cast<std::size_t>(m)];
  }
  // The facet area not covered by discs (negative where discs overlap): its pressure drop is
  // the throat's viscous drag, shared by wetted surface. Without the viscous part it is left
  // out (the forces then no longer balance the walls exactly).
  const Real rest = area - discs;
  std::array<Vec3, 3> c{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  for (int m = 0; m < s.n_spheres; ++m) {
    const auto mm = static_cast<std::size_t>(m);
    const Real share = wetted > 0 ? s.wetted[mm] / wetted : 1.0 / s.n_spheres;
    const Real a = s.disc[mm] + (params.viscous ? rest * share : 0.0);
    c[mm] = a * n;
  }
  return c;
}

/// Builds the operator from the throats' shares (compute_pore_geometry's `shares`).
FluidForceOperator build_force_operator(const PoreMesh& mesh, const PoreGeometry& geometry,
                                        std::span<const ThroatShares> shares, std::size_t n_spheres,
                                        const FluidForceParams& params = {});

/// Forces of the pressure field `cell_pressure` [Pa]: `sphere_force` (resized to the number of
/// spheres) [N] and the outward normal force on each wall [N]. Parallel over spheres, summed in a
/// fixed order: independent of the thread count. Inside a parallel region its two halves are
/// tasks of that team, so call it from one thread of the team (a `single` or `master` block).
void apply_force_operator(const FluidForceOperator& op, std::span<const Real> cell_pressure,
                          std::vector<Vec3>& sphere_force, std::array<Real, n_walls>& wall_force);

}  // namespace p2f::pfv
