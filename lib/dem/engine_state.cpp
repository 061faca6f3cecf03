// EngineState::validate(). The validation is what makes a snapshot
// read from a file safe to step: every index the force and gather loops follow is in range,
// and the gather indexes are exactly the ones the slots define (recomputed and compared).
#include "dem/engine_state.hpp"

#include "core/error.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>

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

/// Every per-sphere and per-slot array of its count, by the fields' descriptions.
void validate_extents(const EngineState& s) {
  state::ExtentCheck check(s.extents());
  describe(s, check);
  if (!check.broken().empty())
    broken(check.broken(), fmt::format("{} values", check.found()),
           fmt::format("must have {}, {}", check.wanted(), state::Extents::name(check.per())));
}

}  // namespace

void EngineState::validate() const {
  params.validate();
  material.validate();
  wall_params.validate();
  validate_extents(*this);
  validate_spheres(spheres);
  const std::size_t n = spheres.n();
  require_box("walls.box", walls.box);
  require_box("verlet.reference_box", verlet.reference_box);
  require_positive("verlet.margin", verlet.margin);
  require_positive("verlet.min_radius", verlet.min_radius);
  if (!(verlet.max_travel >= 0.0 && std::isfinite(verlet.max_travel)))
    broken("verlet.max_travel", fmt::format("{}", verlet.max_travel), "must be finite and >= 0");
  const StepState& t = stepping;
  require_positive("stepping.time_step", t.time_step);
  if (!std::isfinite(t.time)) broken("stepping.time", fmt::format("{}", t.time), "must be finite");
  if (t.step_count < 0) broken("stepping.step_count", fmt::format("{}", t.step_count), "must be >= 0");
  if (t.n_rebuilds < 0) broken("stepping.n_rebuilds", fmt::format("{}", t.n_rebuilds), "must be >= 0");
  if (!(t.drag_rate >= 0.0 && std::isfinite(t.drag_rate)))
    broken("stepping.drag_rate", fmt::format("{}", t.drag_rate), "must be finite and >= 0");
  validate_pairs(pairs, n);
  validate_wall_contacts(wall_contacts, n);
}

}  // namespace p2f::dem
