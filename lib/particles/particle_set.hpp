#pragma once
/// \file Spheres as a structure of arrays with stable ids (docs/code_map.md "Conventions": data layout).

#include "core/state_fields.hpp"
#include "core/types.hpp"
#include "geometry/measures.hpp"

#include <cstddef>
#include <span>
#include <vector>

namespace p2f::particles {

/// The spheres of a simulation. Every per-particle array has size n(); they grow, shrink and
/// reorder together only through add(), resize(), permute() and erase_if(), so they can never
/// fall out of step.
class ParticleSet {
 public:
  /// Number of spheres.
  std::size_t n() const { return id.size(); }
  bool empty() const { return id.empty(); }

  /// Appends a sphere at rest with the given centre [m], radius [m] and density [kg/m^3];
  /// mass and inertia follow from them. Returns its index. The id is `next_id()` unless given.
  std::size_t add(const Vec3& position, Real radius, Real density = 0.0, ParticleId new_id = -1);
  /// Resizes every array (new entries zeroed, ids assigned fresh).
  void resize(std::size_t count);
  /// Reorders every array: new index k holds old index order[k]. `order` must be a permutation.
  void permute(std::span<const std::size_t> order);
  /// Recomputes mass [kg] and moment of inertia [kg m^2] of every sphere from its radius and
  /// `density` [kg/m^3]: m = rho 4/3 pi R^3, I = 2/5 m R^2.
  void set_density(Real density);
  /// Index of the sphere with stable id `pid`, or -1 (linear search; for tools and tests).
  std::ptrdiff_t find(ParticleId pid) const;
  /// The id that add() gives the next sphere.
  ParticleId next_id() const { return next_id_; }
  /// Sets next_id() (restoring a saved set). `next` must exceed every id present.
  void set_next_id(ParticleId next);
  /// Checks that all arrays have the same size and ids are unique; returns false otherwise.
  bool check_invariants() const;

  // Per-particle fields (public data: this is the layout, see class comment).
  std::vector<ParticleId> id;          ///< Stable identifiers.
  std::vector<Vec3> position;          ///< Centre [m].
  std::vector<Vec3> velocity;          ///< Translational velocity [m/s].
  std::vector<Vec3> angular_velocity;  ///< [rad/s].
  std::vector<Vec3> force;             ///< Resultant force of the current step [N].
  std::vector<Vec3> torque;            ///< Resultant torque of the current step [N m].
  std::vector<Vec3> external_force;    ///< Imposed force, e.g. from the fluid [N].
  std::vector<Real> radius;            ///< [m].
  std::vector<Real> mass;              ///< [kg].
  std::vector<Real> inertia;           ///< Moment of inertia about the centre [kg m^2].

  /// The fields, for the state visitors (core/state_fields.hpp).
  template <class Self, class V>
    requires state::Of<Self, ParticleSet>
  friend void describe(Self& s, V& v) {
    using state::Per;
    v.field("id", s.id, "1", Per::sphere);
    v.field("next_id", s.next_id_, "1");
    v.field("position", s.position, "m", Per::sphere);
    v.field("velocity", s.velocity, "m/s", Per::sphere);
    v.field("angular_velocity", s.angular_velocity, "rad/s", Per::sphere);
    v.field("force", s.force, "N", Per::sphere);
    v.field("torque", s.torque, "N*m", Per::sphere);
    v.field("external_force", s.external_force, "N", Per::sphere);
    v.field("radius", s.radius, "m", Per::sphere);
    v.field("mass", s.mass, "kg", Per::sphere);
    v.field("inertia", s.inertia, "kg*m^2", Per::sphere);
  }

 private:
  ParticleId next_id_ = 0;
};

/// Volume of a sphere of radius r [m^3].
inline Real sphere_volume(Real r) { return geometry::ball_volume(r); }

}  // namespace p2f::particles
