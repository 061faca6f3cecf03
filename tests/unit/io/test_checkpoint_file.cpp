// Checkpoint files: snapshot -> write -> read -> restore continues bit for bit; bad files are
// input errors naming the file and the dataset.
#include "io/checkpoint_file.hpp"

#include "../dem/snapshot_scenario.hpp"
#include "core/error.hpp"
#include "io/packing_file.hpp"
#include "io/results_file.hpp"
#include "io_test_support.hpp"

#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

using namespace p2f;
using p2f::dem::test::advance;
using p2f::dem::test::half_run;
using p2f::dem::test::snapshot_scenario;
using p2f::io::test::H5File;
using p2f::io::test::same_bits;
using p2f::io::test::TempDir;

namespace {

io::FileMetadata checkpoint_metadata() {
  io::FileMetadata m;
  m.provenance = {"0.1.0", "c0ffee", "pore2field run case.yaml", "2026-12-15T08:00:00Z", "node7"};
  m.resolved_config = "dem:\n  threads: 2\n";
  return m;
}

/// A loop state with awkward values: -0, a subnormal, NaN with payload, infinities, extreme
/// integers, an empty column, UTF-8 text with newlines, an empty string, a table, optional
/// parts present and absent.
struct Inner {
  Real value = 0.0;
  std::vector<std::uint8_t> flags;
};

template <class Self, class V>
  requires state::Of<Self, Inner>
void describe(Self& s, V& v) {
  v.field("value", s.value, "Pa");
  v.field("flags", s.flags, "1", state::Per::any);
}

struct AwkwardRun {
  Real next_output_time = 0.125;
  std::vector<Real> awkward{-0.0, std::numeric_limits<double>::denorm_min(),
                            std::bit_cast<double>(0x7ff8000000000123ull), std::numeric_limits<double>::infinity(),
                            -1e308};
  std::vector<Real> empty;
  std::int64_t output_counter = 17;
  std::vector<std::int64_t> rng_state{std::numeric_limits<std::int64_t>::min(), -1, 0,
                                      std::numeric_limits<std::int64_t>::max()};
  std::string stage = "drained triaxial, étape 2\nline two";
  std::string empty_text;
  std::vector<std::vector<Real>> table{{1.0, -0.0}, {3.0, 4.5}, {5.0, 6.0}};
  std::optional<Inner> present = Inner{-2.5, {0, 1, 255}};
  std::optional<Inner> absent;
};

template <class Self, class V>
  requires state::Of<Self, AwkwardRun>
void describe(Self& s, V& v) {
  v.field("next_output_time", s.next_output_time, "s");
  v.field("awkward", s.awkward, "1", state::Per::any);
  v.field("empty", s.empty, "m", state::Per::any);
  v.field("output_counter", s.output_counter, "1");
  v.field("rng_state", s.rng_state, "1", state::Per::any);
  v.field("stage", s.stage, "1");
  v.field("empty_text", s.empty_text, "1");
  v.field("table", s.table, "Pa", state::Per::any);
  v.optional("present", s.present);
  v.optional("absent", s.absent);
}

/// A loop without state of its own.
struct NoRun {};
template <class Self, class V>
  requires state::Of<Self, NoRun>
void describe(Self&, V&) {}

bool same_reals(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!same_bits(a[i], b[i])) return false;
  return true;
}

std::string input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

/// A checkpoint of the scenario after 100 steps, written to dir/name.
std::string written(const TempDir& dir, const std::string& name = "c.h5") {
  dem::DemEngine e = snapshot_scenario(1);
  advance(e, 100);
  const std::string path = dir.file(name);
  io::write_checkpoint(path, e.snapshot(), AwkwardRun{}, checkpoint_metadata());
  return path;
}

/// Datasets under the root without a `units` attribute (the metadata's resolved_config aside).
std::vector<std::string> datasets_without_units(const std::string& path, std::size_t& n_datasets) {
  struct Walk {
    std::vector<std::string> missing;
    std::size_t n = 0;
  } walk;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  auto visit = [](hid_t root, const char* name, const H5L_info_t*, void* data) -> herr_t {
    auto& w = *static_cast<Walk*>(data);
    const hid_t object = H5Oopen(root, name, H5P_DEFAULT);
    if (object < 0) return -1;
    const bool dataset = H5Iget_type(object) == H5I_DATASET;
    H5Oclose(object);
    if (!dataset || std::string(name) == "metadata/resolved_config") return 0;
    ++w.n;
    if (H5Aexists_by_name(root, name, "units", H5P_DEFAULT) <= 0) w.missing.push_back(name);
    return 0;
  };
  H5Lvisit(file, H5_INDEX_NAME, H5_ITER_INC, visit, &walk);
  H5Fclose(file);
  n_datasets = walk.n;
  return walk.missing;
}

}  // namespace

TEST_CASE("io: a run checkpointed to a file, read back and restored continues bit-identically", "[io]") {
  TempDir dir;
  const std::string path = dir.file("run/checkpoint.h5");
  dem::DemEngine whole = snapshot_scenario(2);
  advance(whole, 2 * half_run);

  std::optional<dem::DemEngine> first = snapshot_scenario(2);
  advance(*first, half_run);
  const dem::EngineState written_snapshot = first->snapshot();
  io::write_checkpoint(path, written_snapshot, AwkwardRun{}, checkpoint_metadata());
  first.reset();

  io::Checkpoint<AwkwardRun> data = io::read_checkpoint<AwkwardRun>(path);
  CHECK(dem::first_difference(data.engine, written_snapshot) == "");
  dem::DemEngine resumed = dem::DemEngine::restore(std::move(data.engine));
  advance(resumed, half_run);

  bool positions = true, velocities = true, spins = true;
  for (std::size_t i = 0; i < whole.particles().n(); ++i) {
    positions = positions && whole.particles().position[i] == resumed.particles().position[i];
    velocities = velocities && whole.particles().velocity[i] == resumed.particles().velocity[i];
    spins = spins && whole.particles().angular_velocity[i] == resumed.particles().angular_velocity[i];
  }
  CHECK(positions);
  CHECK(velocities);
  CHECK(spins);
  CHECK(whole.contacts().shear == resumed.contacts().shear);
  CHECK(whole.walls().box.hi == resumed.walls().box.hi);
  CHECK(whole.time() == resumed.time());
  CHECK(whole.energy().work_in == resumed.energy().work_in);
  CHECK(dem::first_difference(whole.snapshot(), resumed.snapshot()) == "");
}

TEST_CASE("io: the loop's state and the metadata are read back exactly", "[io]") {
  TempDir dir;
  const io::Checkpoint<AwkwardRun> data = io::read_checkpoint<AwkwardRun>(written(dir));
  CHECK(state::first_difference(data.run, AwkwardRun{}) == "");
  CHECK(data.run.stage == AwkwardRun{}.stage);
  REQUIRE(data.run.present);
  CHECK(data.run.present->flags == std::vector<std::uint8_t>{0, 1, 255});
  CHECK(!data.run.absent);
  CHECK(same_reals(data.run.awkward, AwkwardRun{}.awkward));
  CHECK(data.metadata.kind == "checkpoint");
  CHECK(data.metadata.provenance.git_commit == "c0ffee");
  CHECK(data.metadata.resolved_config == checkpoint_metadata().resolved_config);
}

TEST_CASE("state: first_difference names the first leaf that differs, optional parts included", "[io]") {
  AwkwardRun a, b;
  CHECK(state::first_difference(a, b) == "");
  b.table[2][1] = 6.5;
  CHECK(state::first_difference(a, b) == "table[2][1]");
  b = a;
  b.awkward[0] = 0.0;  // +0 against -0: different bits
  CHECK(state::first_difference(a, b) == "awkward[0]");
  b = a;
  b.present->flags.push_back(3);
  CHECK(state::first_difference(a, b) == "present.flags (size 3 vs 4)");
  b = a;
  b.absent = Inner{};
  CHECK(state::first_difference(a, b) == "absent (present in one only)");
  CHECK(state::first_difference(b, a) == "absent (present in one only)");
}

TEST_CASE("io: a checkpoint of one sphere without any contact slot round-trips", "[io]") {
  TempDir dir;
  particles::ParticleSet s;
  s.add(Vec3(0.5, 0.5, 0.5), 0.01, 0.0, 41);
  Box box;
  box.hi = Vec3(1, 1, 1);
  dem::DemParams params;
  params.gravity = Vec3(0, 0, -9.81);
  dem::DemEngine e(std::move(s), box, {}, params);
  advance(e, 10);
  REQUIRE(e.contacts().size() == 0);
  REQUIRE(e.wall_contacts().size() == 0);
  io::write_checkpoint(dir.file("one.h5"), e.snapshot(), NoRun{}, {});
  io::Checkpoint<NoRun> data = io::read_checkpoint<NoRun>(dir.file("one.h5"));
  CHECK(dem::first_difference(data.engine, e.snapshot()) == "");
  CHECK(data.engine.spheres.next_id() == 42);
  dem::DemEngine resumed = dem::DemEngine::restore(std::move(data.engine));
  advance(resumed, 10);
  advance(e, 10);
  CHECK(dem::first_difference(resumed.snapshot(), e.snapshot()) == "");
}

TEST_CASE("io: a checkpoint file has the documented layout, every dataset with units", "[io]") {
  TempDir dir;
  const std::string path = written(dir);
  H5File f(path);
  CHECK(f.string_attribute("/", "format") == "pore2field-checkpoint");
  CHECK(f.double_attribute("/", "format_version") == 2.0);
  CHECK(f.string_attribute("/metadata", "kind") == "checkpoint");
  CHECK(f.shape("/spheres/position") == std::vector<hsize_t>{300, 3});
  CHECK(f.shape("/spheres/next_id") == std::vector<hsize_t>{});
  CHECK(f.shape("/pairs/first_start") == std::vector<hsize_t>{301});
  CHECK(f.shape("/wall_params/z_max/mode") == std::vector<hsize_t>{});
  CHECK(f.shape("/walls/box/lo") == std::vector<hsize_t>{3});
  CHECK(f.shape("/walls/force") == std::vector<hsize_t>{6});
  CHECK(f.shape("/run/awkward") == std::vector<hsize_t>{5});
  CHECK(f.shape("/run/table") == std::vector<hsize_t>{3, 2});
  CHECK(f.shape("/run/present/flags") == std::vector<hsize_t>{3});
  CHECK(!f.shape("/run/absent/flags"));
  CHECK(f.shape("/run/stage") == std::vector<hsize_t>{});
  CHECK(f.string_attribute("/spheres/angular_velocity", "units") == "rad/s");
  CHECK(f.string_attribute("/spheres/inertia", "units") == "kg*m^2");
  CHECK(f.string_attribute("/energy/work_in", "units") == "J");
  CHECK(f.string_attribute("/run/present/value", "units") == "Pa");
  std::size_t n_datasets = 0;
  CHECK(datasets_without_units(path, n_datasets).empty());
  CHECK(n_datasets > 80);
}

TEST_CASE("io: describe_file summarises a checkpoint", "[io]") {
  TempDir dir;
  const std::string text = io::describe_file(written(dir));
  INFO(text);
  CHECK(text.find("kind:       checkpoint (format pore2field-checkpoint, version 2)") != std::string::npos);
  CHECK(text.find("spheres:    300\n") != std::string::npos);
  CHECK(text.find("step:       100 (time ") != std::string::npos);
  CHECK(text.find("sphere-sphere slots") != std::string::npos);
  CHECK(text.find("run:        absent") == std::string::npos);
  CHECK(text.find("run:        awkward, empty, empty_text, next_output_time, output_counter, present, rng_state, "
                  "stage, table\n") != std::string::npos);
  CHECK(text.find("    shear  (") != std::string::npos);
}

TEST_CASE("io: reading a file that is not a checkpoint names the file and the rule", "[io]") {
  TempDir dir;
  CHECK(input_error_of([&] { io::read_checkpoint<NoRun>(dir.file("none.h5")); }) ==
        "'" + dir.file("none.h5") + "' (no such file)");
  io::test::write_foreign_hdf5(dir.file("foreign.h5"));
  CHECK(input_error_of([&] { io::read_checkpoint<NoRun>(dir.file("foreign.h5")); }) ==
        dir.file("foreign.h5") + ": '/' (no 'format' attribute at the root: not a pore2field file)");
  particles::Packing p;
  p.box.hi = Vec3(1, 1, 1);
  p.spheres.add(Vec3(0.5, 0.5, 0.5), 0.1);
  io::write_packing(dir.file("p.h5"), p, {});
  CHECK(input_error_of([&] { io::read_checkpoint<NoRun>(dir.file("p.h5")); }) ==
        dir.file("p.h5") + ": /@format = pore2field-packing (must be \"pore2field-checkpoint\")");
}

TEST_CASE("io: reading a checkpoint checks datasets, shapes, indices and the snapshot's rules", "[io]") {
  TempDir dir;
  const std::string path = written(dir);
  const std::string good = io::test::read_file(path);
  auto corrupt_and_read = [&](const std::function<void(H5File&)>& corrupt) {
    io::test::write_file(path, good);
    {
      H5File f(path, true);
      corrupt(f);
    }
    return input_error_of([&] { io::read_checkpoint<AwkwardRun>(path); });
  };
  const std::string p = path + ": ";
  CHECK(corrupt_and_read([](H5File& f) { f.remove("/pairs/shear"); }) == p + "'/pairs/shear' (missing dataset)");
  CHECK(corrupt_and_read([](H5File& f) { f.remove("/energy"); }) == p + "'/energy' (missing group)");
  CHECK(corrupt_and_read([](H5File& f) {
          f.replace("/spheres/radius", {2}, {0.1, 0.1});
          f.set_string_attribute("/spheres/radius", "units", "m");
        }) == p + "spheres.radius = 2 values (must have 300, one per sphere)");
  CHECK(corrupt_and_read([](H5File& f) { f.set_string_attribute("/spheres/radius", "units", "mm"); }) ==
        p + "/spheres/radius@units = mm (must be \"m\")");
  CHECK(corrupt_and_read([](H5File& f) { f.replace("/stepping/time", {1}, {0.0}); }) ==
        p + "/stepping/time = shape (1) (must be a scalar)");
  CHECK(corrupt_and_read([](H5File& f) { f.replace("/stepping/step_count", {}, {100.0}); }) ==
        p + "/stepping/step_count = floating-point data (must be an integer dataset)");
  CHECK(corrupt_and_read([](H5File& f) { f.remove("/run/present/value"); }) ==
        p + "'/run/present/value' (missing dataset)");
  const std::size_t m = H5File(path).shape("/pairs/first")->at(0);
  REQUIRE(m > 10);
  CHECK_THAT(corrupt_and_read([&](H5File& f) {
               std::vector<std::int64_t> first(m, 0);
               first[0] = 300;
               f.overwrite("/pairs/first", first);
             }),
             Catch::StartsWith(p + "pairs (first, second)[0] = (300, ") &&
                 Catch::EndsWith("(must satisfy 0 <= first < second < 300 spheres)"));
  CHECK(corrupt_and_read([&](H5File& f) {
          std::vector<std::int64_t> first(m, 0);
          first[3] = std::int64_t{1} << 40;
          f.overwrite("/pairs/first", first);
        }) == p + "/pairs/first[3] = 1099511627776 (must be in [-2147483648, 2147483647])");
  CHECK(corrupt_and_read([&](H5File& f) {
          std::vector<std::int64_t> by_second(m);
          for (std::size_t k = 0; k < m; ++k) by_second[k] = static_cast<std::int64_t>(k);
          f.overwrite("/pairs/by_second", by_second);
        }).rfind(p + "pairs.by_second[", 0) == 0);
  CHECK(corrupt_and_read([](H5File& f) { f.replace("/wall_params/x_min/mode", {}, {2.0}); }) ==
        p + "/wall_params/x_min/mode = floating-point data (must be a string dataset)");
  CHECK_THAT(corrupt_and_read([](H5File& f) { f.overwrite("/spheres/next_id", std::vector<std::int64_t>{5}); }),
             Catch::StartsWith(p + "spheres.id[") && Catch::Contains("(must be in [0, spheres.next_id = 5))"));
  CHECK(corrupt_and_read([](H5File& f) { f.overwrite("/params/damping", std::vector<double>{1.5}); }) ==
        p + "dem.damping = 1.5 (must be in [0, 1))");
  CHECK(corrupt_and_read([](H5File& f) { f.overwrite("/stepping/time_step", std::vector<double>{-1.0}); }) ==
        p + "stepping.time_step = -1 (must be finite and > 0)");
  CHECK(corrupt_and_read([](H5File& f) { f.overwrite("/verlet/needs_rebuild", std::vector<std::int64_t>{2}); }) ==
        p + "/verlet/needs_rebuild = 2 (must be in [0, 1])");
}

TEST_CASE("io: a checkpoint of an earlier layout is refused, naming the version", "[io]") {
  TempDir dir;
  const std::string path = written(dir);
  // format_version is an int64 attribute: rewrite it through HDF5 directly.
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  REQUIRE(file >= 0);
  const hid_t attr = H5Aopen(file, "format_version", H5P_DEFAULT);
  const std::int64_t one = 1;
  REQUIRE(H5Awrite(attr, H5T_NATIVE_INT64, &one) >= 0);
  H5Aclose(attr);
  H5Fclose(file);
  CHECK(input_error_of([&] { io::read_checkpoint<AwkwardRun>(path); }) ==
        path + ": /@format_version = 1 (this pore2field reads checkpoints of version 2 only: restart with the "
               "pore2field that wrote it)");
}

TEST_CASE("io: a checkpoint whose state breaks a rule is not written", "[io]") {
  TempDir dir;
  dem::DemEngine e = snapshot_scenario(1);
  AwkwardRun x;
  x.stage = std::string("a\0b", 3);
  CHECK_THROWS_AS(io::write_checkpoint(dir.file("c.h5"), e.snapshot(), x, {}), RunError);
  x = {};
  x.table[1].push_back(1.0);  // a ragged table
  CHECK_THROWS_AS(io::write_checkpoint(dir.file("c.h5"), e.snapshot(), x, {}), RunError);
  dem::EngineState s = e.snapshot();
  s.pairs.shear.pop_back();
  CHECK_THAT(input_error_of([&] { io::write_checkpoint(dir.file("c.h5"), s, NoRun{}, {}); }),
             Catch::StartsWith(dir.file("c.h5") + ": pairs.shear"));
  CHECK(dir.listing().empty());
}
