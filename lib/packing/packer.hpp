#pragma once
/// \file Growth-and-lubrication packing generator (docs/model.md section 2; the paper's
/// Section 2.2; Chareyre et al. 2002).
///
/// From a loose cloud in a box of fixed walls:
/// 1. growth: every sphere's radius is multiplied by m = 1 + (sigma_goal - sigma)/sigma_goal r
///    every growth_interval steps, sigma the mean wall stress and r = 2 sigma_goal / E until the
///    goal is first reached, 0.2 sigma_goal / E after (r is per application, not per step); the contact friction stays at the
///    material's (high) value until sigma is within 5 % of the goal and the unbalanced force is
///    below max_unbalanced_force;
/// 2. lubrication: the friction coefficient tan(phi) is multiplied by friction_factor every
///    lubrication_interval steps while growth keeps the stress; the packing compacts.
///    Below tan(phi) = 0.01 the next step is zero friction. A step that compacts the packing
///    below the target (at low friction the porosity falls steeply with it) is undone:
///    the packer goes back to the last settled packing above the band and bisects the friction
///    between the two, up to 8 times;
/// 3. when the porosity is at the target, the material's friction is restored (it locks the
///    structure, so the porosity hardly moves, and it is the sample's friction in later stages)
///    and the packing relaxes until the stress is within 1 % of the goal and the unbalanced force
///    is below max_unbalanced_force. If the friction has reached zero and the porosity is still above the
///    target, the packing relaxes and the result says the target is unreachable.
/// When growth at the material's friction already ends (or relaxes) below the target, the packer
/// grows again from the cloud at 60 deg and lubricates from there; when that too is below, the
/// target is refused (not_converged) with the porosity of both growths, the looser packing kept.
/// A packing in the band is accepted at equilibrium only, and a relaxed packing further than
/// porosity_tolerance from the target is refused whatever the path, so no result misses its
/// target silently.
/// If a sphere is crushed during growth (the DEM reports an overlap beyond its limit: a fine
/// sphere caught between growing coarse ones, which the mean stress does not see), growth goes
/// back to a snapshot taken before (at most 400 steps earlier) and goes on at half the rate, up
/// to four times; a packing that never fails is not changed by this.
/// The packing is finally scaled back homothetically so that its radii are the PSD's own (the
/// linear contact law makes stresses invariant under that scaling; K* is too).

#include "core/error.hpp"
#include "core/progress.hpp"
#include "dem/dem_params.hpp"
#include "dem/measures.hpp"
#include "packing/pack_params.hpp"
#include "particles/material.hpp"
#include "particles/packing.hpp"

#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace p2f::packing {


/// Column-wise history (same shape as io::History): step, time, stage (0 growth, 1 lubrication,
/// 2 relaxation), porosity, friction (tan phi), mean_stress, unbalanced_force, coordination,
/// growth_factor.
using PackHistory = std::map<std::string, std::vector<double>>;

/// What the packer produced.
struct PackResult {
  particles::Packing packing;    ///< At the PSD's scale, walls at the final box.
  PackHistory history;
  /// ok; not_converged when the target porosity is unreachable (the packing is then the
  /// densest one reached, frictionless and stable, or the loosest growth), when the relaxed
  /// porosity misses the target by more than the tolerance, or max_steps ran out; unstable when the DEM
  /// diverged. The packing is the state reached in every case.
  Status status;
  dem::DemMeasures final_measures;  ///< Of the packing before the homothetic scaling.
  Real growth_factor = 1.0;     ///< Final radius / cloud radius [-].
  /// Friction angle at which the target porosity was reached [rad]; the packing itself ends at
  /// the material's friction (restored for the relaxation) unless the target was unreachable.
  Real friction_angle = 0.0;
  /// Friction angle of the growth that made this packing [rad]: the material's, or 60 deg when
  /// growth at the material's compacted below the target and the packer grew again.
  Real growth_friction_angle = 0.0;
  /// Porosity at the end of the growth at the material's friction when a second growth followed
  /// [-]; -1 when there was one growth.
  Real first_growth_porosity = -1.0;
  std::int64_t steps = 0;              ///< Of the trajectory that made the packing.
  /// Steps run and then undone: a first growth given up for a looser one, growth gone back
  /// after a crushed sphere, lubrication past the band undone by a friction bisection. The work
  /// done is steps + steps_discarded.
  std::int64_t steps_discarded = 0;
  std::int64_t rebuilds = 0;
  /// Times growth went back after a crushed sphere (each halving the growth rate).
  int growth_backoffs = 0;
  /// Lubrication steps undone because they compacted below the target (each one halves
  /// the friction interval between the last packing above the band and the one below).
  int friction_bisections = 0;
  /// The growth rate at the end relative to the law's: 2^-growth_backoffs.
  Real growth_rate_scale() const { return std::ldexp(1.0, -growth_backoffs); }
  Real wall_seconds = 0.0;
};

/// Packs the cloud. `material.friction_angle` is the initial (high) friction. Throws
/// InputError for invalid parameters; every numerical outcome is in the result's status.
PackResult pack(const particles::Packing& cloud, const particles::Material& material,
                const dem::DemParams& dem, const PackParams& params, Progress* progress = nullptr);

}  // namespace p2f::packing
