#pragma once
/// \file Parameters of the DEM engine (YAML section `dem`).

#include "core/state_fields.hpp"
#include "core/types.hpp"
#include "dem/contact_law.hpp"

namespace p2f::dem {

/// Integration, damping and neighbour-search settings. Defaults suit quasi-static work.
struct DemParams {
  /// Time step [s]; 0 chooses time_step_safety x the critical step, re-estimated at each
  /// neighbour-list rebuild.
  Real time_step = 0.0;
  /// Safety factor on the critical time step [-], in (0, 1].
  Real time_step_safety = 0.5;
  /// Cundall local damping lambda [-], in [0, 1): F_c (1 - lambda sign(F_c v_c)).
  Real damping = 0.2;
  /// Gravity [m/s^2].
  Vec3 gravity = Vec3::Zero();
  /// Verlet margin as a fraction of the smallest radius [-], > 0: pairs closer than 2 margin
  /// are candidates, the list is rebuilt when a sphere has moved (plus grown) by the margin.
  Real verlet_margin = 0.2;
  /// Contact law.
  ContactLawKind contact_law = ContactLawKind::linear;
  /// Threads [-]; 0: the OpenMP default (1 below 4096 spheres). Results do not depend on it.
  int threads = 0;
  /// Steps between two stability checks (energy budget, overlap, finiteness) [-], >= 1.
  int check_interval = 20;
  /// Largest admissible overlap as a fraction of the smaller radius [-], in (0, 1]: beyond it
  /// the run stops as unstable (spheres passing through each other).
  Real max_overlap_ratio = 0.5;

  /// Throws InputError (without location) naming the first rule broken.
  void validate() const;
};

template <class Self, class V>
  requires state::Of<Self, DemParams>
void describe(Self& p, V& v) {
  v.field("time_step", p.time_step, "s");
  v.field("time_step_safety", p.time_step_safety, "1");
  v.field("damping", p.damping, "1");
  v.field("gravity", p.gravity, "m/s^2");
  v.field("verlet_margin", p.verlet_margin, "1");
  v.field("contact_law", p.contact_law, "1");
  v.field("threads", p.threads, "1");
  v.field("check_interval", p.check_interval, "1");
  v.field("max_overlap_ratio", p.max_overlap_ratio, "1");
}

}  // namespace p2f::dem
