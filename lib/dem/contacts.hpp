#pragma once
/// \file Contacts: candidate pairs from the broad phase with their tangential history
/// (docs/ARCHITECTURE.md "Data layout": arrays keyed by the sorted pair, history surviving
/// neighbour-list rebuilds).
///
/// A slot exists for every candidate pair; it is a contact while the spheres overlap. Per-slot
/// results of the force pass (force, moment term) are stored so that each particle sums its own
/// slots in a fixed order: the resultants do not depend on the thread count.

#include "core/types.hpp"
#include "dem/broad_phase.hpp"

#include <vector>

namespace p2f::dem {

/// Sphere-sphere slots, sorted by (first, second), first < second.
struct PairContacts {
  std::vector<Index> first;
  std::vector<Index> second;
  std::vector<Vec3> shear;     ///< Tangential force on `second` [N] (history).
  std::vector<Vec3> normal;    ///< Unit normal first -> second at the last step.
  std::vector<Real> overlap;   ///< Overlap of the last step [m]; <= 0: not touching.
  std::vector<Real> stiffness; ///< Normal stiffness of the last step [N/m]; 0 when not touching.
  std::vector<Vec3> force;     ///< Contact force on `second` of the last step [N].
  std::vector<Vec3> moment;    ///< n x shear of the last step [N], torque = -(R - d/2) moment.
  /// Gather index: slots with first == p are [first_start[p], first_start[p + 1]); slots with
  /// second == p are by_second[second_start[p] .. second_start[p + 1]).
  std::vector<Index> first_start;
  std::vector<Index> second_start;
  std::vector<Index> by_second;

  std::size_t size() const { return first.size(); }
  /// Replaces the slots by `pairs` (sorted) for `n_particles` spheres; a pair already present
  /// keeps its shear, normal and overlap, a new one starts untouched.
  void reset(const CandidatePairs& pairs, std::size_t n_particles);
};

/// Sphere-wall slots, sorted by (particle, wall).
struct WallContacts {
  std::vector<Index> particle;
  std::vector<int> wall;
  std::vector<Vec3> shear;     ///< Tangential force on the particle [N] (history).
  std::vector<Real> overlap;   ///< [m]; <= 0: not touching.
  std::vector<Real> stiffness; ///< [N/m]; 0 when not touching.
  std::vector<Vec3> force;     ///< Wall force on the particle of the last step [N].
  std::vector<Vec3> moment;    ///< n x shear [N], torque on the particle = (R - d/2) moment.
  std::vector<Index> particle_start;  ///< Slots of particle p: [particle_start[p], particle_start[p+1]).

  std::size_t size() const { return particle.size(); }
  /// Replaces the slots by (particle, wall) pairs (sorted), keeping the history of those present.
  void reset(const std::vector<Index>& new_particle, const std::vector<int>& new_wall,
             std::size_t n_particles);
};

}  // namespace p2f::dem
