#pragma once
/// \file The complete state of a DemEngine between two steps, as plain structs with one
/// description of their fields each (describe(), core/state_fields.hpp): the engine holds them,
/// a snapshot copies them, and the snapshot compare, the size checks and the checkpoint files
/// all walk the same descriptions.
///
/// DemEngine::snapshot() copies it; DemEngine::restore() rebuilds an engine from it without
/// re-sorting the spheres, rebuilding the neighbour lists or re-measuring the initial energy, so
/// that the next step() of the restored engine does exactly what the next step() of the
/// original would have done. Everything is kept in the engine's internal order (the spheres as
/// sorted along the space-filling order at construction; the slots sorted by their keys), so
/// the contact slots' particle indices stay valid.

#include "core/state_fields.hpp"
#include "dem/periodic_cell.hpp"
#include "core/types.hpp"
#include "dem/broad_phase.hpp"
#include "dem/contacts.hpp"
#include "dem/dem_params.hpp"
#include "dem/walls.hpp"
#include "particles/material.hpp"
#include "particles/particle_set.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace p2f::dem {

/// Verlet-list bookkeeping: the state at the last neighbour-list rebuild and the travel since.
struct VerletState {
  std::vector<Vec3> reference_position;  ///< Sphere centres at the last rebuild [m].
  std::vector<Real> reference_radius;    ///< Radii at the last rebuild [m].
  Box reference_box;                     ///< Wall positions at the last rebuild [m].
  Real max_travel = 0.0;  ///< Largest sphere displacement + growth + wall travel since [m].
  Real margin = 0.0;      ///< Verlet margin in use [m].
  Real min_radius = 0.0;  ///< Smallest radius [m] (set at rebuild, scaled by growth).
  bool needs_rebuild = true;  ///< A rebuild is due at the next step.
};

/// Energy accounting of the stability checks [J].
struct EnergyAccount {
  Real initial = 0.0;            ///< Kinetic + elastic energy at construction.
  Real initial_potential = 0.0;  ///< Gravity potential at construction.
  Real work_in = 0.0;            ///< Work of walls, external forces and growth since.
  Real step_kinetic = 0.0;       ///< Kinetic energy after the last step.
  Real step_potential = 0.0;     ///< Gravity potential after the last step.
};

/// The time stepping.
struct StepState {
  Real time_step = 0.0;           ///< Time step in use [s].
  Real time = 0.0;                ///< Simulated time [s].
  std::int64_t step_count = 0;    ///< Steps done.
  std::int64_t n_rebuilds = 0;    ///< Neighbour-list rebuilds done.
  bool warned_time_step = false;  ///< The "time step above critical" warning was given.
  Real drag_rate = 0.0;           ///< Declared drag rate of the external forces [1/s].
};

/// Everything a DemEngine holds between two steps: the engine keeps its state in exactly this
/// struct, so a snapshot is a copy of it. The thread count in use is not part of it: it follows
/// from params.threads (and, for 0, from the OpenMP default) when restored, and the trajectory
/// does not depend on it.
struct EngineState {
  /// The spheres in the engine's order, every field (ids, next_id(), positions, velocities
  /// v(t - dt/2), angular velocities, forces and torques of the last step, external forces,
  /// radii, masses, inertias).
  particles::ParticleSet spheres;
  /// Material, including the current sphere-sphere friction angle (set_friction_angle()).
  particles::Material material;
  DemParams params;
  WallParams wall_params;       ///< Wall controls now (they may change between steps).
  WallState walls;              ///< Wall positions, velocities, forces, stiffnesses, displacements.
  PairContacts pairs;           ///< Sphere-sphere slots with shear history and gather indexes.
  WallContacts wall_contacts;   ///< Sphere-wall slots with shear history and gather index.
  BroadPhaseStats broad_phase;  ///< Statistics of the last neighbour search.
  VerletState verlet;
  EnergyAccount energy;
  StepState stepping;
  PeriodicCell cell;            ///< Periodic axes and image counters.

  /// The counts the fields' extents refer to (spheres, slots).
  state::Extents extents() const { return {spheres.n(), pairs.size(), wall_contacts.size()}; }

  /// Throws InputError naming the first broken rule (e.g. "pairs.second[12] = 3 (must be >
  /// pairs.first[12] = 5 and < 400 spheres)"): parameters, material and wall controls valid;
  /// every per-sphere and per-slot array of its count (state::ExtentCheck), N >= 1, unique ids
  /// below next_id, positive finite radii, masses and inertias; finite time step > 0 and valid
  /// boxes; slots sorted by their keys with indices in range; gather indexes equal to the ones
  /// their slots define. A snapshot from DemEngine::snapshot() always passes; one read from a
  /// file may not.
  void validate() const;
};

template <class Self, class V>
  requires state::Of<Self, VerletState>
void describe(Self& s, V& v) {
  v.field("reference_position", s.reference_position, "m", state::Per::sphere);
  v.field("reference_radius", s.reference_radius, "m", state::Per::sphere);
  v.group("reference_box", s.reference_box);
  v.field("max_travel", s.max_travel, "m");
  v.field("margin", s.margin, "m");
  v.field("min_radius", s.min_radius, "m");
  v.field("needs_rebuild", s.needs_rebuild, "1");
}

template <class Self, class V>
  requires state::Of<Self, EnergyAccount>
void describe(Self& s, V& v) {
  v.field("initial", s.initial, "J");
  v.field("initial_potential", s.initial_potential, "J");
  v.field("work_in", s.work_in, "J");
  v.field("step_kinetic", s.step_kinetic, "J");
  v.field("step_potential", s.step_potential, "J");
}

template <class Self, class V>
  requires state::Of<Self, StepState>
void describe(Self& s, V& v) {
  v.field("time_step", s.time_step, "s");
  v.field("time", s.time, "s");
  v.field("step_count", s.step_count, "1");
  v.field("n_rebuilds", s.n_rebuilds, "1");
  v.field("warned_time_step", s.warned_time_step, "1");
  v.field("drag_rate", s.drag_rate, "1/s");
}

/// The engine's state as groups of the same names (a checkpoint's root groups).
template <class Self, class V>
  requires state::Of<Self, EngineState>
void describe(Self& s, V& v) {
  v.group("spheres", s.spheres);
  v.group("material", s.material);
  v.group("params", s.params);
  v.group("wall_params", s.wall_params);
  v.group("walls", s.walls);
  v.group("pairs", s.pairs);
  v.group("wall_contacts", s.wall_contacts);
  v.group("broad_phase", s.broad_phase);
  v.group("verlet", s.verlet);
  v.group("energy", s.energy);
  v.group("stepping", s.stepping);
  v.group("cell", s.cell);
}

/// Name and index of the first field in which `a` and `b` differ bit for bit (e.g.
/// "pairs.shear[17]"), or an empty string when they are identical. For tests and restart checks.
inline std::string first_difference(const EngineState& a, const EngineState& b) {
  return state::first_difference(a, b);
}

}  // namespace p2f::dem
