#pragma once
/// \file Contacts: candidate pairs from the broad phase with their tangential history
/// (docs/code_map.md "Conventions", data layout: arrays keyed by the sorted pair, history surviving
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

template <class Self, class V>
  requires state::Of<Self, PairContacts>
void describe(Self& c, V& v) {
  using state::Per;
  v.field("first", c.first, "1", Per::pair);
  v.field("second", c.second, "1", Per::pair);
  v.field("shear", c.shear, "N", Per::pair);
  v.field("normal", c.normal, "1", Per::pair);
  v.field("overlap", c.overlap, "m", Per::pair);
  v.field("stiffness", c.stiffness, "N/m", Per::pair);
  v.field("force", c.force, "N", Per::pair);
  v.field("moment", c.moment, "N", Per::pair);
  v.field("first_start", c.first_start, "1", Per::sphere_plus_one);
  v.field("second_start", c.second_start, "1", Per::sphere_plus_one);
  v.field("by_second", c.by_second, "1", Per::pair);
}

template <class Self, class V>
  requires state::Of<Self, WallContacts>
void describe(Self& c, V& v) {
  using state::Per;
  v.field("particle", c.particle, "1", Per::wall_contact);
  v.field("wall", c.wall, "1", Per::wall_contact);
  v.field("shear", c.shear, "N", Per::wall_contact);
  v.field("overlap", c.overlap, "m", Per::wall_contact);
  v.field("stiffness", c.stiffness, "N/m", Per::wall_contact);
  v.field("force", c.force, "N", Per::wall_contact);
  v.field("moment", c.moment, "N", Per::wall_contact);
  v.field("particle_start", c.particle_start, "1", Per::sphere_plus_one);
}

}  // namespace p2f::dem
