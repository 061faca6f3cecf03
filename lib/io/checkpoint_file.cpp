// Checkpoint files (layout in checkpoint_file.hpp): the engine snapshot field by field, each
// read back with its type, shape and index ranges checked before the snapshot's own rules.
#include "io/checkpoint_file.hpp"

#include "io/atomic_file.hpp"
#include "io/detail/file_format.hpp"
#include "io/detail/hdf5_data.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <limits>

namespace p2f::io {

namespace {

using detail::DatasetInfo;
using detail::Handle;
using detail::ObjectKind;
using detail::Shape;

constexpr std::string_view extras_units = "unspecified";
constexpr std::array<std::string_view, 3> extras_groups{"reals", "integers", "strings"};

// ---- writing ---------------------------------------------------------------

/// Creates a group and writes its datasets, each with its units.
class GroupWriter {
 public:
  GroupWriter(hid_t file, const std::string& name) : group_(detail::create_group(file, name)) {}

  void real(const std::string& name, double v, std::string_view units) {
    detail::write_doubles(group_.get(), name, &v, {}, units);
  }
  void reals(const std::string& name, const std::vector<double>& v, std::string_view units) {
    detail::write_doubles(group_.get(), name, v.data(), {v.size()}, units);
  }
  void reals(const std::string& name, const std::array<double, n_walls>& v, std::string_view units) {
    detail::write_doubles(group_.get(), name, v.data(), {v.size()}, units);
  }
  void vector(const std::string& name, const Vec3& v, std::string_view units) {
    detail::write_doubles(group_.get(), name, v.data(), {3}, units);
  }
  void vectors(const std::string& name, const std::vector<Vec3>& v, std::string_view units) {
    const std::vector<double> flat = detail::flatten(v);
    detail::write_doubles(group_.get(), name, flat.data(), {v.size(), 3}, units);
  }
  void integer(const std::string& name, std::int64_t v, std::string_view units = "1") {
    detail::write_int64s(group_.get(), name, &v, {}, units);
  }
  template <class T>
  void integers(const std::string& name, const std::vector<T>& v, std::string_view units = "1") {
    const std::vector<std::int64_t> wide(v.begin(), v.end());
    detail::write_int64s(group_.get(), name, wide.data(), {wide.size()}, units);
  }
  void string(const std::string& name, std::string_view text, std::string_view units = "1") {
    detail::write_string_dataset(group_.get(), name, text);
    Handle dataset = detail::open_dataset(group_.get(), name);
    detail::set_string_attribute(dataset.get(), "units", units);
  }

 private:
  Handle group_;
};

void write_spheres(hid_t file, const particles::ParticleSet& s) {
  GroupWriter g(file, "/spheres");
  g.integers("id", s.id);
  g.integer("next_id", s.next_id());
  g.vectors("position", s.position, "m");
  g.vectors("velocity", s.velocity, "m/s");
  g.vectors("angular_velocity", s.angular_velocity, "rad/s");
  g.vectors("force", s.force, "N");
  g.vectors("torque", s.torque, "N*m");
  g.vectors("external_force", s.external_force, "N");
  g.reals("radius", s.radius, "m");
  g.reals("mass", s.mass, "kg");
  g.reals("inertia", s.inertia, "kg*m^2");
}

void write_settings(hid_t file, const dem::EngineSnapshot& s) {
  {
    GroupWriter g(file, "/material");
    g.real("density", s.material.density, "kg/m^3");
    g.real("young_modulus", s.material.young_modulus, "Pa");
    g.real("stiffness_ratio", s.material.stiffness_ratio, "1");
    g.real("friction_angle", s.material.friction_angle, "rad");
  }
  {
    const dem::DemParams& p = s.params;
    GroupWriter g(file, "/params");
    g.real("time_step", p.time_step, "s");
    g.real("time_step_safety", p.time_step_safety, "1");
    g.real("damping", p.damping, "1");
    g.vector("gravity", p.gravity, "m/s^2");
    g.real("verlet_margin", p.verlet_margin, "1");
    g.string("contact_law", dem::to_string(p.contact_law));
    g.integer("threads", p.threads);
    g.integer("check_interval", p.check_interval);
    g.real("max_overlap_ratio", p.max_overlap_ratio, "1");
  }
  GroupWriter g(file, "/wall_params");
  std::vector<std::int64_t> mode;
  std::array<double, n_walls> velocity{}, target_stress{}, servo_gain{}, max_velocity{};
  for (std::size_t w = 0; w < n_walls; ++w) {
    const dem::WallControl& c = s.wall_params.faces[w];
    mode.push_back(static_cast<std::int64_t>(c.mode));
    velocity[w] = c.velocity;
    target_stress[w] = c.target_stress;
    servo_gain[w] = c.servo_gain;
    max_velocity[w] = c.max_velocity;
  }
  g.integers("mode", mode);
  g.reals("velocity", velocity, "m/s");
  g.reals("target_stress", target_stress, "Pa");
  g.reals("servo_gain", servo_gain, "1");
  g.reals("max_velocity", max_velocity, "m/s");
  g.real("friction_angle", s.wall_params.friction_angle, "rad");
}

void write_contacts(hid_t file, const dem::PairContacts& c, const dem::WallContacts& w) {
  {
    GroupWriter g(file, "/pairs");
    g.integers("first", c.first);
    g.integers("second", c.second);
    g.vectors("shear", c.shear, "N");
    g.vectors("normal", c.normal, "1");
    g.reals("overlap", c.overlap, "m");
    g.reals("stiffness", c.stiffness, "N/m");
    g.vectors("force", c.force, "N");
    g.vectors("moment", c.moment, "N");
    g.integers("first_start", c.first_start);
    g.integers("second_start", c.second_start);
    g.integers("by_second", c.by_second);
  }
  GroupWriter g(file, "/wall_contacts");
  g.integers("particle", w.particle);
  g.integers("wall", w.wall);
  g.vectors("shear", w.shear, "N");
  g.reals("overlap", w.overlap, "m");
  g.reals("stiffness", w.stiffness, "N/m");
  g.vectors("force", w.force, "N");
  g.vectors("moment", w.moment, "N");
  g.integers("particle_start", w.particle_start);
}

void write_state(hid_t file, const dem::EngineSnapshot& s) {
  {
    GroupWriter g(file, "/walls");
    g.vector("box_lo", s.walls.box.lo, "m");
    g.vector("box_hi", s.walls.box.hi, "m");
    g.reals("velocity", s.walls.velocity, "m/s");
    g.reals("force", s.walls.force, "N");
    g.reals("stiffness", s.walls.stiffness, "N/m");
    g.reals("displacement", s.walls.displacement, "m");
    g.reals("external_force", s.walls.external_force, "N");
  }
  {
    GroupWriter g(file, "/broad_phase");
    g.integer("n_levels", s.broad_phase.n_levels);
    g.integer("n_cells", static_cast<std::int64_t>(s.broad_phase.n_cells));
    g.integer("n_candidates", static_cast<std::int64_t>(s.broad_phase.n_candidates));
  }
  {
    const dem::VerletState& v = s.verlet;
    GroupWriter g(file, "/verlet");
    g.vectors("reference_position", v.reference_position, "m");
    g.reals("reference_radius", v.reference_radius, "m");
    g.vector("reference_box_lo", v.reference_box.lo, "m");
    g.vector("reference_box_hi", v.reference_box.hi, "m");
    g.real("max_travel", v.max_travel, "m");
    g.real("margin", v.margin, "m");
    g.real("min_radius", v.min_radius, "m");
    g.integer("needs_rebuild", v.needs_rebuild ? 1 : 0);
  }
  {
    const dem::EnergyAccount& e = s.energy;
    GroupWriter g(file, "/energy");
    g.real("initial", e.initial, "J");
    g.real("initial_potential", e.initial_potential, "J");
    g.real("work_in", e.work_in, "J");
    g.real("step_kinetic", e.step_kinetic, "J");
    g.real("step_potential", e.step_potential, "J");
  }
  GroupWriter g(file, "/state");
  g.real("time_step", s.time_step, "s");
  g.real("time", s.time, "s");
  g.integer("step_count", s.step_count);
  g.integer("n_rebuilds", s.n_rebuilds);
  g.integer("warned_time_step", s.warned_time_step ? 1 : 0);
  g.real("drag_rate", s.drag_rate, "1/s");
}

/// RunError when an extras name cannot be an HDF5 link name or a string holds a NUL.
void check_extras(const CheckpointExtras& extras) {
  auto check_name = [](std::string_view group, const std::string& name) {
    if (!detail::is_link_name(name))
      throw RunError(fmt::format("checkpoint extras {} name '{}' must be non-empty, not '.', without '/'",
                                 group, name));
  };
  for (const auto& item : extras.reals) check_name("reals", item.first);
  for (const auto& item : extras.integers) check_name("integers", item.first);
  for (const auto& [name, text] : extras.strings) {
    check_name("strings", name);
    if (text.find('\0') != std::string::npos)
      throw RunError(fmt::format("checkpoint extras string '{}' must not contain NUL characters", name));
  }
}

void write_extras(hid_t file, const CheckpointExtras& extras) {
  Handle root = detail::create_group(file, "/extras");
  {
    GroupWriter g(file, "/extras/reals");
    for (const auto& [name, values] : extras.reals) g.reals(name, values, extras_units);
  }
  {
    GroupWriter g(file, "/extras/integers");
    for (const auto& [name, values] : extras.integers) g.integers(name, values, extras_units);
  }
  GroupWriter g(file, "/extras/strings");
  for (const auto& [name, text] : extras.strings) g.string(name, text, extras_units);
}

// ---- reading ---------------------------------------------------------------

/// Reads the datasets of one group of a user file, checking type, shape and ranges; every
/// error names the file and the dataset.
class GroupReader {
 public:
  GroupReader(hid_t file, const std::string& path, std::string group)
      : file_(file), path_(path), group_(std::move(group)) {}

  /// Length of the 1-dimensional numeric dataset `name` (sets the size of the others).
  std::size_t length(const std::string& name, H5T_class_t cls) const {
    const DatasetInfo info = detail::require_dataset(file_, path_, full(name), cls);
    if (info.shape.size() != 1)
      throw input_error({path_}, full(name), "shape " + detail::shape_str(info.shape), "must be 1-dimensional");
    return static_cast<std::size_t>(info.shape[0]);
  }
  double real(const std::string& name) const { return doubles(name, {}, "")[0]; }
  std::vector<double> reals(const std::string& name, std::size_t n, std::string_view reason) const {
    return doubles(name, {n}, reason);
  }
  std::array<double, n_walls> per_wall(const std::string& name) const {
    const std::vector<double> v = doubles(name, {n_walls}, ", one per wall");
    std::array<double, n_walls> a{};
    std::copy(v.begin(), v.end(), a.begin());
    return a;
  }
  Vec3 vector(const std::string& name) const {
    const std::vector<double> v = doubles(name, {3}, "");
    return Vec3(v[0], v[1], v[2]);
  }
  std::vector<Vec3> vectors(const std::string& name, std::size_t n, std::string_view reason) const {
    return detail::unflatten(doubles(name, {n, 3}, reason));
  }
  /// A scalar integer in [lo, hi].
  std::int64_t integer(const std::string& name, std::int64_t lo, std::int64_t hi) const {
    return checked_integers<std::int64_t>(name, {}, "", lo, hi)[0];
  }
  /// n integers in [lo, hi] (and in the range of T).
  template <class T>
  std::vector<T> integers(const std::string& name, std::size_t n, std::string_view reason, std::int64_t lo,
                          std::int64_t hi) const {
    return checked_integers<T>(name, Shape{n}, reason, lo, hi);
  }
  std::string string(const std::string& name) const {
    const DatasetInfo info = detail::require_dataset(file_, path_, full(name), H5T_STRING);
    detail::require_shape(path_, full(name), info, {}, "");
    return detail::read_string_dataset(file_, full(name));
  }

 private:
  std::string full(const std::string& name) const { return group_ + "/" + name; }

  std::vector<double> doubles(const std::string& name, const Shape& shape, std::string_view reason) const {
    const DatasetInfo info = detail::require_dataset(file_, path_, full(name), H5T_FLOAT);
    detail::require_shape(path_, full(name), info, shape, reason);
    return detail::read_doubles(file_, full(name));
  }

  template <class T>
  std::vector<T> checked_integers(const std::string& name, const Shape& shape, std::string_view reason,
                                  std::int64_t lo, std::int64_t hi) const {
    const DatasetInfo info = detail::require_dataset(file_, path_, full(name), H5T_INTEGER);
    detail::require_shape(path_, full(name), info, shape, reason);
    const std::vector<std::int64_t> wide = detail::read_int64s(file_, full(name));
    lo = std::max<std::int64_t>(lo, std::numeric_limits<T>::min());
    hi = std::min<std::int64_t>(hi, std::numeric_limits<T>::max());
    std::vector<T> out;
    out.reserve(wide.size());
    for (std::size_t i = 0; i < wide.size(); ++i) {
      if (wide[i] < lo || wide[i] > hi)
        throw input_error({path_}, shape.empty() ? full(name) : fmt::format("{}[{}]", full(name), i),
                          std::to_string(wide[i]), fmt::format("must be in [{}, {}]", lo, hi));
      out.push_back(static_cast<T>(wide[i]));
    }
    return out;
  }

  hid_t file_;
  const std::string& path_;
  std::string group_;
};

constexpr std::int64_t max_int64 = std::numeric_limits<std::int64_t>::max();

particles::ParticleSet read_spheres(hid_t file, const std::string& path) {
  const GroupReader r(file, path, "/spheres");
  const std::size_t n = r.length("id", H5T_INTEGER);
  const std::string like = ", one per sphere of /spheres/id";
  particles::ParticleSet s;
  s.resize(n);
  s.id = r.integers<ParticleId>("id", n, like, 0, max_int64 - 1);
  const ParticleId largest = n > 0 ? *std::max_element(s.id.begin(), s.id.end()) : -1;
  s.set_next_id(r.integer("next_id", largest + 1, max_int64));
  s.position = r.vectors("position", n, like);
  s.velocity = r.vectors("velocity", n, like);
  s.angular_velocity = r.vectors("angular_velocity", n, like);
  s.force = r.vectors("force", n, like);
  s.torque = r.vectors("torque", n, like);
  s.external_force = r.vectors("external_force", n, like);
  s.radius = r.reals("radius", n, like);
  s.mass = r.reals("mass", n, like);
  s.inertia = r.reals("inertia", n, like);
  return s;
}

void read_settings(hid_t file, const std::string& path, dem::EngineSnapshot& s) {
  {
    const GroupReader r(file, path, "/material");
    s.material.density = r.real("density");
    s.material.young_modulus = r.real("young_modulus");
    s.material.stiffness_ratio = r.real("stiffness_ratio");
    s.material.friction_angle = r.real("friction_angle");
  }
  {
    const GroupReader r(file, path, "/params");
    dem::DemParams& p = s.params;
    p.time_step = r.real("time_step");
    p.time_step_safety = r.real("time_step_safety");
    p.damping = r.real("damping");
    p.gravity = r.vector("gravity");
    p.verlet_margin = r.real("verlet_margin");
    const std::string law = r.string("contact_law");
    if (!dem::parse_contact_law(law, p.contact_law))
      throw input_error({path}, "/params/contact_law", law,
                        fmt::format("must be one of: {}", fmt::join(dem::contact_law_names(), ", ")));
    constexpr std::int64_t max_int = std::numeric_limits<int>::max();
    p.threads = static_cast<int>(r.integer("threads", 0, max_int));
    p.check_interval = static_cast<int>(r.integer("check_interval", 1, max_int));
    p.max_overlap_ratio = r.real("max_overlap_ratio");
  }
  const GroupReader r(file, path, "/wall_params");
  const std::vector<int> mode = r.integers<int>("mode", n_walls, ", one per wall", 0, 2);
  const auto velocity = r.per_wall("velocity");
  const auto target_stress = r.per_wall("target_stress");
  const auto servo_gain = r.per_wall("servo_gain");
  const auto max_velocity = r.per_wall("max_velocity");
  for (std::size_t w = 0; w < n_walls; ++w) {
    dem::WallControl& c = s.wall_params.faces[w];
    c.mode = static_cast<dem::WallMode>(mode[w]);
    c.velocity = velocity[w];
    c.target_stress = target_stress[w];
    c.servo_gain = servo_gain[w];
    c.max_velocity = max_velocity[w];
  }
  s.wall_params.friction_angle = r.real("friction_angle");
}

void read_contacts(hid_t file, const std::string& path, std::size_t n, dem::EngineSnapshot& s) {
  const auto last = static_cast<std::int64_t>(n) - 1;
  const std::string per_sphere_plus_one = fmt::format(", N + 1 for the N = {} spheres", n);
  {
    const GroupReader r(file, path, "/pairs");
    dem::PairContacts& c = s.pairs;
    const std::size_t m = r.length("first", H5T_INTEGER);
    const auto slots = static_cast<std::int64_t>(m);
    const std::string like = ", one per slot of /pairs/first";
    c.first = r.integers<dem::Index>("first", m, like, 0, last);
    c.second = r.integers<dem::Index>("second", m, like, 0, last);
    c.shear = r.vectors("shear", m, like);
    c.normal = r.vectors("normal", m, like);
    c.overlap = r.reals("overlap", m, like);
    c.stiffness = r.reals("stiffness", m, like);
    c.force = r.vectors("force", m, like);
    c.moment = r.vectors("moment", m, like);
    c.first_start = r.integers<dem::Index>("first_start", n + 1, per_sphere_plus_one, 0, slots);
    c.second_start = r.integers<dem::Index>("second_start", n + 1, per_sphere_plus_one, 0, slots);
    c.by_second = r.integers<dem::Index>("by_second", m, like, 0, slots - 1);
  }
  const GroupReader r(file, path, "/wall_contacts");
  dem::WallContacts& c = s.wall_contacts;
  const std::size_t m = r.length("particle", H5T_INTEGER);
  const std::string like = ", one per slot of /wall_contacts/particle";
  c.particle = r.integers<dem::Index>("particle", m, like, 0, last);
  c.wall = r.integers<int>("wall", m, like, 0, n_walls - 1);
  c.shear = r.vectors("shear", m, like);
  c.overlap = r.reals("overlap", m, like);
  c.stiffness = r.reals("stiffness", m, like);
  c.force = r.vectors("force", m, like);
  c.moment = r.vectors("moment", m, like);
  c.particle_start = r.integers<dem::Index>("particle_start", n + 1, per_sphere_plus_one, 0,
                                            static_cast<std::int64_t>(m));
}

void read_state(hid_t file, const std::string& path, std::size_t n, dem::EngineSnapshot& s) {
  {
    const GroupReader r(file, path, "/walls");
    s.walls.box.lo = r.vector("box_lo");
    s.walls.box.hi = r.vector("box_hi");
    s.walls.velocity = r.per_wall("velocity");
    s.walls.force = r.per_wall("force");
    s.walls.stiffness = r.per_wall("stiffness");
    s.walls.displacement = r.per_wall("displacement");
    s.walls.external_force = r.per_wall("external_force");
  }
  {
    const GroupReader r(file, path, "/broad_phase");
    s.broad_phase.n_levels = static_cast<int>(r.integer("n_levels", 0, std::numeric_limits<int>::max()));
    s.broad_phase.n_cells = static_cast<std::size_t>(r.integer("n_cells", 0, max_int64));
    s.broad_phase.n_candidates = static_cast<std::size_t>(r.integer("n_candidates", 0, max_int64));
  }
  {
    const GroupReader r(file, path, "/verlet");
    dem::VerletState& v = s.verlet;
    const std::string like = ", one per sphere of /spheres/id";
    v.reference_position = r.vectors("reference_position", n, like);
    v.reference_radius = r.reals("reference_radius", n, like);
    v.reference_box.lo = r.vector("reference_box_lo");
    v.reference_box.hi = r.vector("reference_box_hi");
    v.max_travel = r.real("max_travel");
    v.margin = r.real("margin");
    v.min_radius = r.real("min_radius");
    v.needs_rebuild = r.integer("needs_rebuild", 0, 1) == 1;
  }
  {
    const GroupReader r(file, path, "/energy");
    dem::EnergyAccount& e = s.energy;
    e.initial = r.real("initial");
    e.initial_potential = r.real("initial_potential");
    e.work_in = r.real("work_in");
    e.step_kinetic = r.real("step_kinetic");
    e.step_potential = r.real("step_potential");
  }
  const GroupReader r(file, path, "/state");
  s.time_step = r.real("time_step");
  s.time = r.real("time");
  s.step_count = r.integer("step_count", 0, max_int64);
  s.n_rebuilds = r.integer("n_rebuilds", 0, max_int64);
  s.warned_time_step = r.integer("warned_time_step", 0, 1) == 1;
  s.drag_rate = r.real("drag_rate");
}

CheckpointExtras read_extras(hid_t file, const std::string& path) {
  CheckpointExtras extras;
  for (std::string_view group : extras_groups) {
    const std::string name = fmt::format("/extras/{}", group);
    if (detail::object_kind(file, name) != ObjectKind::group) continue;
    Handle g = detail::open_group(file, name);
    const GroupReader r(file, path, name);
    for (const detail::Child& child : detail::children(g.get())) {
      if (child.kind != ObjectKind::dataset) throw input_error({path}, "", name + "/" + child.name, "must be a dataset");
      if (group == "reals") {
        extras.reals[child.name] = r.reals(child.name, r.length(child.name, H5T_FLOAT), "");
      } else if (group == "integers") {
        extras.integers[child.name] = r.integers<std::int64_t>(
            child.name, r.length(child.name, H5T_INTEGER), "", std::numeric_limits<std::int64_t>::min(), max_int64);
      } else {
        extras.strings[child.name] = r.string(child.name);
      }
    }
  }
  return extras;
}

}  // namespace

void write_checkpoint(const std::string& path, const dem::EngineSnapshot& snapshot,
                      const CheckpointExtras& extras, const FileMetadata& meta) {
  detail::QuietErrors quiet;
  try {
    snapshot.validate();
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", path, e.what()));
  }
  check_extras(extras);
  try {
    AtomicFile out(path);
    Handle file = detail::create_file(out.temp_path());
    detail::write_header(file.get(), detail::checkpoint_format, meta);
    write_spheres(file.get(), snapshot.spheres);
    write_settings(file.get(), snapshot);
    write_contacts(file.get(), snapshot.pairs, snapshot.wall_contacts);
    write_state(file.get(), snapshot);
    write_extras(file.get(), extras);
    file.close();
    out.commit();
  } catch (const detail::Hdf5Error& e) {
    throw RunError(fmt::format("cannot write '{}': {}", path, e.what()));
  }
}

CheckpointData read_checkpoint(const std::string& path) {
  detail::QuietErrors quiet;
  Handle file = detail::open_user_file(path);
  return detail::reading_user_file(path, [&] {
    const std::string format = detail::pore2field_format(file.get(), path);
    if (format != detail::checkpoint_format)
      throw input_error({path}, "/@format", format,
                        fmt::format("must be \"{}\"", detail::checkpoint_format));
    CheckpointData data;
    dem::EngineSnapshot& s = data.snapshot;
    s.spheres = read_spheres(file.get(), path);
    read_settings(file.get(), path, s);
    read_contacts(file.get(), path, s.spheres.n(), s);
    read_state(file.get(), path, s.spheres.n(), s);
    try {
      s.validate();
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: {}", path, e.what()));
    }
    data.extras = read_extras(file.get(), path);
    data.metadata = detail::read_metadata(file.get());
    return data;
  });
}

}  // namespace p2f::io
