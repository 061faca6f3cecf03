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

/// Extras with awkward values: -0, a subnormal, NaN with payload, infinities, extreme integers,
/// an empty column, UTF-8 text with newlines.
io::CheckpointExtras awkward_extras() {
  io::CheckpointExtras x;
  x.reals["next_output_time"] = {0.125};
  x.reals["awkward"] = {-0.0, std::numeric_limits<double>::denorm_min(), std::bit_cast<double>(0x7ff8000000000123ull),
                        std::numeric_limits<double>::infinity(), -1e308};
  x.reals["empty"] = {};
  x.integers["output_counter"] = {17};
  x.integers["rng_state"] = {std::numeric_limits<std::int64_t>::min(), -1, 0, std::numeric_limits<std::int64_t>::max()};
  x.strings["stage"] = "drained triaxial, étape 2\nline two";
  x.strings["empty"] = "";
  return x;
}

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
  io::write_checkpoint(path, e.snapshot(), awkward_extras(), checkpoint_metadata());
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
  const dem::EngineSnapshot written_snapshot = first->snapshot();
  io::write_checkpoint(path, written_snapshot, awkward_extras(), checkpoint_metadata());
  first.reset();

  io::CheckpointData data = io::read_checkpoint(path);
  CHECK(dem::first_difference(data.snapshot, written_snapshot) == "");
  dem::DemEngine resumed = dem::DemEngine::restore(std::move(data.snapshot));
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

TEST_CASE("io: checkpoint extras and metadata are read back exactly", "[io]") {
  TempDir dir;
  const io::CheckpointData data = io::read_checkpoint(written(dir));
  const io::CheckpointExtras x = awkward_extras();
  REQUIRE(data.extras.reals.size() == x.reals.size());
  for (const auto& [name, values] : x.reals) {
    INFO(name);
    CHECK(same_reals(data.extras.reals.at(name), values));
  }
  CHECK(data.extras.integers == x.integers);
  CHECK(data.extras.strings == x.strings);
  CHECK(data.metadata.kind == "checkpoint");
  CHECK(data.metadata.provenance.git_commit == "c0ffee");
  CHECK(data.metadata.resolved_config == checkpoint_metadata().resolved_config);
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
  io::write_checkpoint(dir.file("one.h5"), e.snapshot(), {}, {});
  io::CheckpointData data = io::read_checkpoint(dir.file("one.h5"));
  CHECK(dem::first_difference(data.snapshot, e.snapshot()) == "");
  CHECK(data.snapshot.spheres.next_id() == 42);
  CHECK(data.extras.reals.empty());
  dem::DemEngine resumed = dem::DemEngine::restore(std::move(data.snapshot));
  advance(resumed, 10);
  advance(e, 10);
  CHECK(dem::first_difference(resumed.snapshot(), e.snapshot()) == "");
}

TEST_CASE("io: a checkpoint file has the documented layout, every dataset with units", "[io]") {
  TempDir dir;
  const std::string path = written(dir);
  H5File f(path);
  CHECK(f.string_attribute("/", "format") == "pore2field-checkpoint");
  CHECK(f.double_attribute("/", "format_version") == 1.0);
  CHECK(f.string_attribute("/metadata", "kind") == "checkpoint");
  CHECK(f.shape("/spheres/position") == std::vector<hsize_t>{300, 3});
  CHECK(f.shape("/spheres/next_id") == std::vector<hsize_t>{});
  CHECK(f.shape("/pairs/first_start") == std::vector<hsize_t>{301});
  CHECK(f.shape("/wall_params/mode") == std::vector<hsize_t>{6});
  CHECK(f.shape("/extras/reals/awkward") == std::vector<hsize_t>{5});
  CHECK(f.shape("/extras/strings/stage") == std::vector<hsize_t>{});
  CHECK(f.string_attribute("/spheres/angular_velocity", "units") == "rad/s");
  CHECK(f.string_attribute("/spheres/inertia", "units") == "kg*m^2");
  CHECK(f.string_attribute("/energy/work_in", "units") == "J");
  CHECK(f.string_attribute("/extras/integers/rng_state", "units") == "unspecified");
  std::size_t n_datasets = 0;
  CHECK(datasets_without_units(path, n_datasets).empty());
  CHECK(n_datasets > 80);
}

TEST_CASE("io: describe_file summarises a checkpoint", "[io]") {
  TempDir dir;
  const std::string text = io::describe_file(written(dir));
  INFO(text);
  CHECK(text.find("kind:       checkpoint (format pore2field-checkpoint, version 1)") != std::string::npos);
  CHECK(text.find("spheres:    300\n") != std::string::npos);
  CHECK(text.find("step:       100 (time ") != std::string::npos);
  CHECK(text.find("sphere-sphere slots") != std::string::npos);
  CHECK(text.find("extras:     reals/awkward, reals/empty, reals/next_output_time, integers/output_counter") !=
        std::string::npos);
  CHECK(text.find("    shear  (") != std::string::npos);
}

TEST_CASE("io: reading a file that is not a checkpoint names the file and the rule", "[io]") {
  TempDir dir;
  CHECK(input_error_of([&] { io::read_checkpoint(dir.file("none.h5")); }) ==
        "'" + dir.file("none.h5") + "' (no such file)");
  io::test::write_foreign_hdf5(dir.file("foreign.h5"));
  CHECK(input_error_of([&] { io::read_checkpoint(dir.file("foreign.h5")); }) ==
        dir.file("foreign.h5") + ": '/' (no 'format' attribute at the root: not a pore2field file)");
  particles::Packing p;
  p.box.hi = Vec3(1, 1, 1);
  p.spheres.add(Vec3(0.5, 0.5, 0.5), 0.1);
  io::write_packing(dir.file("p.h5"), p, {});
  CHECK(input_error_of([&] { io::read_checkpoint(dir.file("p.h5")); }) ==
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
    return input_error_of([&] { io::read_checkpoint(path); });
  };
  const std::string p = path + ": ";
  CHECK(corrupt_and_read([](H5File& f) { f.remove("/pairs/shear"); }) == p + "'/pairs/shear' (missing dataset)");
  CHECK(corrupt_and_read([](H5File& f) { f.remove("/energy"); }) == p + "'/energy/initial' (missing dataset)");
  CHECK(corrupt_and_read([](H5File& f) { f.replace("/spheres/radius", {2}, {0.1, 0.1}); }) ==
        p + "/spheres/radius = shape (2) (must have shape (300), one per sphere of /spheres/id)");
  CHECK(corrupt_and_read([](H5File& f) { f.replace("/state/time", {1}, {0.0}); }) ==
        p + "/state/time = shape (1) (must have shape scalar)");
  CHECK(corrupt_and_read([](H5File& f) { f.replace("/state/step_count", {}, {100.0}); }) ==
        p + "/state/step_count = floating-point data (must be an integer dataset)");
  const std::size_t m = H5File(path).shape("/pairs/first")->at(0);
  REQUIRE(m > 10);
  CHECK(corrupt_and_read([&](H5File& f) {
          std::vector<std::int64_t> first(m, 0);
          first[3] = 300;
          f.overwrite("/pairs/first", first);
        }) == p + "/pairs/first[3] = 300 (must be in [0, 299])");
  CHECK(corrupt_and_read([&](H5File& f) {
          std::vector<std::int64_t> by_second(m);
          for (std::size_t k = 0; k < m; ++k) by_second[k] = static_cast<std::int64_t>(k);
          f.overwrite("/pairs/by_second", by_second);
        }).rfind(p + "pairs.by_second[", 0) == 0);
  CHECK(corrupt_and_read([](H5File& f) { f.overwrite("/wall_params/mode", std::vector<std::int64_t>(6, 3)); }) ==
        p + "/wall_params/mode[0] = 3 (must be in [0, 2])");
  CHECK(corrupt_and_read([](H5File& f) { f.overwrite("/spheres/next_id", std::vector<std::int64_t>{5}); })
            .rfind(p + "/spheres/next_id = 5 (must be in [", 0) == 0);
  CHECK(corrupt_and_read([](H5File& f) { f.overwrite("/params/damping", std::vector<double>{1.5}); }) ==
        p + "dem.damping = 1.5 (must be in [0, 1))");
  CHECK(corrupt_and_read([](H5File& f) { f.overwrite("/state/time_step", std::vector<double>{-1.0}); }) ==
        p + "time_step = -1 (must be finite and > 0)");
}

TEST_CASE("io: a checkpoint with bad extras or an inconsistent snapshot is not written", "[io]") {
  TempDir dir;
  dem::DemEngine e = snapshot_scenario(1);
  io::CheckpointExtras x;
  x.reals["a/b"] = {1.0};
  CHECK_THROWS_AS(io::write_checkpoint(dir.file("c.h5"), e.snapshot(), x, {}), RunError);
  x = {};
  x.strings["s"] = std::string("a\0b", 3);
  CHECK_THROWS_AS(io::write_checkpoint(dir.file("c.h5"), e.snapshot(), x, {}), RunError);
  dem::EngineSnapshot s = e.snapshot();
  s.pairs.shear.pop_back();
  CHECK_THAT(input_error_of([&] { io::write_checkpoint(dir.file("c.h5"), s, {}, {}); }),
             Catch::StartsWith(dir.file("c.h5") + ": pairs.shear"));
  CHECK(dir.listing().empty());
}
