// EngineSnapshot::validate() and first_difference(). The validation is what makes a snapshot
// read from a file safe to step: every index the force and gather loops follow is in range,
// and the gather indexes are exactly the ones the slots define (recomputed and compared).
#include "dem/engine_snapshot.hpp"

#include "core/error.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <concepts>
#include <cstring>
#include <type_traits>

namespace p2f::dem {
namespace {

[[noreturn]] void broken(const std::string& key, const std::string& value, const std::string& rule) {
  throw input_error({}, key, value, rule);
}

template <class T>
void require_size(const std::string& key, const std::vector<T>& v, std::size_t n, std::string_view what) {
  if (v.size() != n) broken(key, fmt::format("{} values", v.size()), fmt::format("must have {} ({})", n, what));
}

void require_finite(const std::string& key, const std::vector<Vec3>& v) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!v[i].allFinite())
      broken(fmt::format("{}[{}]", key, i), fmt::format("[{}, {}, {}]", v[i][0], v[i][1], v[i][2]), "must be finite");
}

void require_positive(const std::string& key, const std::vector<Real>& v) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!(v[i] > 0.0 && std::isfinite(v[i]))) broken(fmt::format("{}[{}]", key, i), fmt::format("{}", v[i]), "must be finite and > 0");
}

void require_positive(const std::string& key, Real v) {
  if (!(v > 0.0 && std::isfinite(v))) broken(key, fmt::format("{}", v), "must be finite and > 0");
}

void require_box(const std::string& key, const Box& b) {
  if (!b.is_valid())
    broken(key, fmt::format("[{}, {}, {}] .. [{}, {}, {}]", b.lo[0], b.lo[1], b.lo[2], b.hi[0], b.hi[1], b.hi[2]),
           "must have positive, finite edges");
}

template <class T>
void require_same_index(const std::string& key, const std::vector<T>& stored, const std::vector<T>& expected) {
  require_size(key, stored, expected.size(), "the gather index the slots define");
  for (std::size_t i = 0; i < stored.size(); ++i)
    if (stored[i] != expected[i])
      broken(fmt::format("{}[{}]", key, i), fmt::format("{}", stored[i]),
             fmt::format("must be {}, as the slots define", expected[i]));
}

void validate_spheres(const particles::ParticleSet& s) {
  const std::size_t n = s.n();
  if (n == 0) broken("spheres.id", "0 values", "must hold at least one sphere");
  const std::string per_sphere = "one per sphere of spheres.id";
  require_size("spheres.position", s.position, n, per_sphere);
  require_size("spheres.velocity", s.velocity, n, per_sphere);
  require_size("spheres.angular_velocity", s.angular_velocity, n, per_sphere);
  require_size("spheres.force", s.force, n, per_sphere);
  require_size("spheres.torque", s.torque, n, per_sphere);
  require_size("spheres.external_force", s.external_force, n, per_sphere);
  require_size("spheres.radius", s.radius, n, per_sphere);
  require_size("spheres.mass", s.mass, n, per_sphere);
  require_size("spheres.inertia", s.inertia, n, per_sphere);
  for (std::size_t i = 0; i < n; ++i)
    if (!(s.id[i] >= 0 && s.id[i] < s.next_id()))
      broken(fmt::format("spheres.id[{}]", i), fmt::format("{}", s.id[i]),
             fmt::format("must be in [0, spheres.next_id = {})", s.next_id()));
  if (!s.check_invariants()) broken("spheres.id", fmt::format("{} ids", n), "must be unique");
  require_finite("spheres.position", s.position);
  require_finite("spheres.velocity", s.velocity);
  require_finite("spheres.angular_velocity", s.angular_velocity);
  require_finite("spheres.force", s.force);
  require_finite("spheres.torque", s.torque);
  require_finite("spheres.external_force", s.external_force);
  require_positive("spheres.radius", s.radius);
  require_positive("spheres.mass", s.mass);
  require_positive("spheres.inertia", s.inertia);
}

void validate_pairs(const PairContacts& c, std::size_t n) {
  const std::size_t m = c.size();
  const std::string per_slot = "one per slot of pairs.first";
  require_size("pairs.second", c.second, m, per_slot);
  require_size("pairs.shear", c.shear, m, per_slot);
  require_size("pairs.normal", c.normal, m, per_slot);
  require_size("pairs.overlap", c.overlap, m, per_slot);
  require_size("pairs.stiffness", c.stiffness, m, per_slot);
  require_size("pairs.force", c.force, m, per_slot);
  require_size("pairs.moment", c.moment, m, per_slot);
  for (std::size_t s = 0; s < m; ++s) {
    const Index i = c.first[s], j = c.second[s];
    if (!(i >= 0 && i < j && static_cast<std::size_t>(j) < n))
      broken(fmt::format("pairs (first, second)[{}]", s), fmt::format("({}, {})", i, j),
             fmt::format("must satisfy 0 <= first < second < {} spheres", n));
    if (s > 0 && !(std::pair(c.first[s - 1], c.second[s - 1]) < std::pair(i, j)))
      broken(fmt::format("pairs (first, second)[{}]", s), fmt::format("({}, {})", i, j),
             fmt::format("must follow ({}, {}) in increasing order", c.first[s - 1], c.second[s - 1]));
  }
  PairContacts expected;
  expected.reset(CandidatePairs{c.first, c.second}, n);
  require_same_index("pairs.first_start", c.first_start, expected.first_start);
  require_same_index("pairs.second_start", c.second_start, expected.second_start);
  require_same_index("pairs.by_second", c.by_second, expected.by_second);
}

void validate_wall_contacts(const WallContacts& c, std::size_t n) {
  const std::size_t m = c.size();
  const std::string per_slot = "one per slot of wall_contacts.particle";
  require_size("wall_contacts.wall", c.wall, m, per_slot);
  require_size("wall_contacts.shear", c.shear, m, per_slot);
  require_size("wall_contacts.overlap", c.overlap, m, per_slot);
  require_size("wall_contacts.stiffness", c.stiffness, m, per_slot);
  require_size("wall_contacts.force", c.force, m, per_slot);
  require_size("wall_contacts.moment", c.moment, m, per_slot);
  for (std::size_t s = 0; s < m; ++s) {
    const Index p = c.particle[s];
    const int w = c.wall[s];
    if (!(p >= 0 && static_cast<std::size_t>(p) < n && w >= 0 && w < n_walls))
      broken(fmt::format("wall_contacts (particle, wall)[{}]", s), fmt::format("({}, {})", p, w),
             fmt::format("must satisfy 0 <= particle < {} spheres, 0 <= wall < {}", n, n_walls));
    if (s > 0 && !(std::pair(c.particle[s - 1], c.wall[s - 1]) < std::pair(p, w)))
      broken(fmt::format("wall_contacts (particle, wall)[{}]", s), fmt::format("({}, {})", p, w),
             fmt::format("must follow ({}, {}) in increasing order", c.particle[s - 1], c.wall[s - 1]));
  }
  WallContacts expected;
  expected.reset(c.particle, c.wall, n);
  require_same_index("wall_contacts.particle_start", c.particle_start, expected.particle_start);
}

// ---- bitwise comparison ------------------------------------------------------

bool same_value(Real a, Real b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_value(const Vec3& a, const Vec3& b) {
  return same_value(a[0], b[0]) && same_value(a[1], b[1]) && same_value(a[2], b[2]);
}
bool same_value(const Box& a, const Box& b) { return same_value(a.lo, b.lo) && same_value(a.hi, b.hi); }
template <class T>
  requires std::integral<T> || std::is_enum_v<T>
bool same_value(T a, T b) {
  return a == b;
}

/// Records the first field that differs.
class Differ {
 public:
  const std::string& where() const { return where_; }

  template <class T>
  void check(const std::string& name, const T& a, const T& b) {
    if (where_.empty() && !same_value(a, b)) where_ = name;
  }
  template <class T>
  void check(const std::string& name, const std::vector<T>& a, const std::vector<T>& b) {
    if (!where_.empty()) return;
    if (a.size() != b.size()) {
      where_ = fmt::format("{} (size {} vs {})", name, a.size(), b.size());
      return;
    }
    for (std::size_t i = 0; i < a.size() && where_.empty(); ++i) check(fmt::format("{}[{}]", name, i), a[i], b[i]);
  }
  template <class T, std::size_t N>
  void check(const std::string& name, const std::array<T, N>& a, const std::array<T, N>& b) {
    for (std::size_t i = 0; i < N && where_.empty(); ++i) check(fmt::format("{}[{}]", name, i), a[i], b[i]);
  }

 private:
  std::string where_;
};

void compare_spheres(Differ& d, const particles::ParticleSet& a, const particles::ParticleSet& b) {
  d.check("spheres.id", a.id, b.id);
  d.check("spheres.next_id", a.next_id(), b.next_id());
  d.check("spheres.position", a.position, b.position);
  d.check("spheres.velocity", a.velocity, b.velocity);
  d.check("spheres.angular_velocity", a.angular_velocity, b.angular_velocity);
  d.check("spheres.force", a.force, b.force);
  d.check("spheres.torque", a.torque, b.torque);
  d.check("spheres.external_force", a.external_force, b.external_force);
  d.check("spheres.radius", a.radius, b.radius);
  d.check("spheres.mass", a.mass, b.mass);
  d.check("spheres.inertia", a.inertia, b.inertia);
}

void compare_settings(Differ& d, const EngineSnapshot& a, const EngineSnapshot& b) {
  d.check("material.density", a.material.density, b.material.density);
  d.check("material.young_modulus", a.material.young_modulus, b.material.young_modulus);
  d.check("material.stiffness_ratio", a.material.stiffness_ratio, b.material.stiffness_ratio);
  d.check("material.friction_angle", a.material.friction_angle, b.material.friction_angle);
  const DemParams& p = a.params;
  const DemParams& q = b.params;
  d.check("params.time_step", p.time_step, q.time_step);
  d.check("params.time_step_safety", p.time_step_safety, q.time_step_safety);
  d.check("params.damping", p.damping, q.damping);
  d.check("params.gravity", p.gravity, q.gravity);
  d.check("params.verlet_margin", p.verlet_margin, q.verlet_margin);
  d.check("params.contact_law", p.contact_law, q.contact_law);
  d.check("params.threads", p.threads, q.threads);
  d.check("params.check_interval", p.check_interval, q.check_interval);
  d.check("params.max_overlap_ratio", p.max_overlap_ratio, q.max_overlap_ratio);
  for (std::size_t w = 0; w < n_walls; ++w) {
    const WallControl& f = a.wall_params.faces[w];
    const WallControl& g = b.wall_params.faces[w];
    const std::string key = "wall_params." + wall_name(static_cast<int>(w));
    d.check(key + ".mode", f.mode, g.mode);
    d.check(key + ".velocity", f.velocity, g.velocity);
    d.check(key + ".target_stress", f.target_stress, g.target_stress);
    d.check(key + ".servo_gain", f.servo_gain, g.servo_gain);
    d.check(key + ".max_velocity", f.max_velocity, g.max_velocity);
  }
  d.check("wall_params.friction_angle", a.wall_params.friction_angle, b.wall_params.friction_angle);
}

void compare_contacts(Differ& d, const EngineSnapshot& a, const EngineSnapshot& b) {
  const PairContacts& p = a.pairs;
  const PairContacts& q = b.pairs;
  d.check("pairs.first", p.first, q.first);
  d.check("pairs.second", p.second, q.second);
  d.check("pairs.shear", p.shear, q.shear);
  d.check("pairs.normal", p.normal, q.normal);
  d.check("pairs.overlap", p.overlap, q.overlap);
  d.check("pairs.stiffness", p.stiffness, q.stiffness);
  d.check("pairs.force", p.force, q.force);
  d.check("pairs.moment", p.moment, q.moment);
  d.check("pairs.first_start", p.first_start, q.first_start);
  d.check("pairs.second_start", p.second_start, q.second_start);
  d.check("pairs.by_second", p.by_second, q.by_second);
  const WallContacts& w = a.wall_contacts;
  const WallContacts& v = b.wall_contacts;
  d.check("wall_contacts.particle", w.particle, v.particle);
  d.check("wall_contacts.wall", w.wall, v.wall);
  d.check("wall_contacts.shear", w.shear, v.shear);
  d.check("wall_contacts.overlap", w.overlap, v.overlap);
  d.check("wall_contacts.stiffness", w.stiffness, v.stiffness);
  d.check("wall_contacts.force", w.force, v.force);
  d.check("wall_contacts.moment", w.moment, v.moment);
  d.check("wall_contacts.particle_start", w.particle_start, v.particle_start);
}

void compare_state(Differ& d, const EngineSnapshot& a, const EngineSnapshot& b) {
  d.check("walls.box", a.walls.box, b.walls.box);
  d.check("walls.velocity", a.walls.velocity, b.walls.velocity);
  d.check("walls.force", a.walls.force, b.walls.force);
  d.check("walls.stiffness", a.walls.stiffness, b.walls.stiffness);
  d.check("walls.displacement", a.walls.displacement, b.walls.displacement);
  d.check("walls.external_force", a.walls.external_force, b.walls.external_force);
  d.check("broad_phase.n_levels", a.broad_phase.n_levels, b.broad_phase.n_levels);
  d.check("broad_phase.n_cells", a.broad_phase.n_cells, b.broad_phase.n_cells);
  d.check("broad_phase.n_candidates", a.broad_phase.n_candidates, b.broad_phase.n_candidates);
  d.check("verlet.reference_position", a.verlet.reference_position, b.verlet.reference_position);
  d.check("verlet.reference_radius", a.verlet.reference_radius, b.verlet.reference_radius);
  d.check("verlet.reference_box", a.verlet.reference_box, b.verlet.reference_box);
  d.check("verlet.max_travel", a.verlet.max_travel, b.verlet.max_travel);
  d.check("verlet.margin", a.verlet.margin, b.verlet.margin);
  d.check("verlet.min_radius", a.verlet.min_radius, b.verlet.min_radius);
  d.check("verlet.needs_rebuild", a.verlet.needs_rebuild, b.verlet.needs_rebuild);
  d.check("energy.initial", a.energy.initial, b.energy.initial);
  d.check("energy.initial_potential", a.energy.initial_potential, b.energy.initial_potential);
  d.check("energy.work_in", a.energy.work_in, b.energy.work_in);
  d.check("energy.step_kinetic", a.energy.step_kinetic, b.energy.step_kinetic);
  d.check("energy.step_potential", a.energy.step_potential, b.energy.step_potential);
  d.check("time_step", a.time_step, b.time_step);
  d.check("time", a.time, b.time);
  d.check("step_count", a.step_count, b.step_count);
  d.check("n_rebuilds", a.n_rebuilds, b.n_rebuilds);
  d.check("warned_time_step", a.warned_time_step, b.warned_time_step);
  d.check("drag_rate", a.drag_rate, b.drag_rate);
}

}  // namespace

void EngineSnapshot::validate() const {
  params.validate();
  material.validate();
  wall_params.validate();
  validate_spheres(spheres);
  const std::size_t n = spheres.n();
  require_box("walls.box", walls.box);
  require_box("verlet.reference_box", verlet.reference_box);
  require_size("verlet.reference_position", verlet.reference_position, n, "one per sphere");
  require_size("verlet.reference_radius", verlet.reference_radius, n, "one per sphere");
  require_positive("verlet.margin", verlet.margin);
  require_positive("verlet.min_radius", verlet.min_radius);
  if (!(verlet.max_travel >= 0.0 && std::isfinite(verlet.max_travel)))
    broken("verlet.max_travel", fmt::format("{}", verlet.max_travel), "must be finite and >= 0");
  require_positive("time_step", time_step);
  if (!std::isfinite(time)) broken("time", fmt::format("{}", time), "must be finite");
  if (step_count < 0) broken("step_count", fmt::format("{}", step_count), "must be >= 0");
  if (n_rebuilds < 0) broken("n_rebuilds", fmt::format("{}", n_rebuilds), "must be >= 0");
  validate_pairs(pairs, n);
  validate_wall_contacts(wall_contacts, n);
}

std::string first_difference(const EngineSnapshot& a, const EngineSnapshot& b) {
  Differ d;
  compare_spheres(d, a.spheres, b.spheres);
  compare_settings(d, a, b);
  compare_contacts(d, a, b);
  compare_state(d, a, b);
  return d.where();
}

}  // namespace p2f::dem
