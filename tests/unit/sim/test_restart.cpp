// Checkpoints and restarts of staged runs (issue 6): a run restarted from a checkpoint written
// in a settle, consolidation or flow stage ends in exactly the state of the run that was not
// interrupted (positions compared bit for bit, time series line for line), with the coupling
// carried over (held forces between solves, a compressible fluid's pressures, records so far).
#include "../io/io_test_support.hpp"

#include "io/checkpoint_file.hpp"
#include "io/packing_file.hpp"
#include "packing/packer.hpp"
#include "particles/loose_cloud.hpp"
#include "sim/stages.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <optional>

using namespace p2f;
using p2f::io::test::read_file;
using p2f::io::test::TempDir;

namespace {

/// 300 beads of 1 mm packed once for every test of this file.
const std::string& packing_file() {
  static TempDir dir;
  static const std::string path = [&] {
    particles::PsdParams psd;
    particles::LooseCloudParams cloud;
    cloud.n = 300;
    cloud.seed = 5;
    cloud.aspect = Vec3(1, 1, 1.5);
    dem::DemParams dem;
    dem.threads = 1;
    packing::PackParams pack;
    pack.target_porosity = 0.45;
    const packing::PackResult r = packing::pack(particles::make_loose_cloud(psd, cloud), {}, dem, pack);
    REQUIRE(r.status.ok());
    const std::string p = dir.file("packed.h5");
    io::write_packing(p, r.packing, {}, {});
    return p;
  }();
  return path;
}

sim::StageParams stage(std::string name, sim::StageKind kind) {
  sim::StageParams s;
  s.name = std::move(name);
  s.kind = kind;
  s.walls.faces[z_max].mode = dem::WallMode::stress;
  s.walls.faces[z_max].target_stress = 10e3;
  return s;
}

sim::RunSettings settings(const TempDir& dir);

/// The loaded sample settled under a new load on the top wall (a few thousand steps).
sim::RunSettings settle_settings(const TempDir& dir) {
  sim::RunSettings in = settings(dir);
  sim::StageParams s = stage("settle", sim::StageKind::settle);
  s.walls.faces[z_max].target_stress = 30e3;
  in.stages.push_back(s);
  return in;
}

sim::RunSettings settings(const TempDir& dir) {
  sim::RunSettings in;
  in.dem.threads = 1;
  in.flow.viscosity = 0.1;
  in.output.directory = dir.path().string();
  in.output.name = "run";
  in.output.write_text = false;
  sim::StageParams load = stage("load", sim::StageKind::load);
  load.packing = packing_file();
  in.stages.push_back(load);
  return in;
}

/// Flow from z_min (2 kPa) to z_max (0) under the stage's walls.
sim::StageParams injection_stage() {
  sim::StageParams s = stage("inject", sim::StageKind::flow);
  s.pressure[z_min].imposed_pressure = true;
  s.pressure[z_min].pressure = 2e3;
  s.pressure[z_max].imposed_pressure = true;
  return s;
}

struct Outcome {
  particles::Packing packing;
  std::string csv;
  std::vector<sim::StageReport> reports;
};

Outcome run(const sim::RunSettings& in, const std::string& stem, const std::string& csv_stage,
            const sim::RestartPoint* restart = nullptr) {
  sim::RunSettings s = in;
  s.output.name = stem;
  Outcome o;
  o.reports = sim::run_stages(s, {}, ProgressStyle::none, restart);
  for (const sim::StageReport& r : o.reports) {
    INFO(r.name << ": " << r.status.message);
    REQUIRE(r.status.ok());
  }
  const std::filesystem::path dir(s.output.directory);
  o.packing = io::read_packing((dir / (stem + "_packing.h5")).string());
  if (!csv_stage.empty()) o.csv = read_file((dir / (stem + "_" + csv_stage + ".csv")).string());
  return o;
}

/// Runs `in` whole with the first of `intervals` whose last checkpoint falls in the last stage
/// (and, with `between_solves`, between two solves), restarts from it and compares. Several
/// candidates: where a checkpoint lands depends on the trajectory (the automatic step, the
/// remesh steps), which a compiler or an instruction set changes at round-off.
void check_restart(sim::RunSettings in, const std::string& last_stage, std::vector<std::int64_t> intervals,
                   bool between_solves = false, bool remesh_pending = false) {
  TempDir dir;
  in.output.directory = dir.path().string();
  const std::string checkpoint = dir.file("run_checkpoint.h5");
  std::optional<Outcome> found;
  std::optional<sim::RestartPoint> restart;
  for (const std::int64_t interval : intervals) {
    std::filesystem::remove(checkpoint);
    in.output.checkpoint_interval = interval;
    Outcome whole = run(in, "run", last_stage);
    if (!std::filesystem::exists(checkpoint)) continue;
    sim::RestartPoint point{checkpoint, sim::read_run_checkpoint(checkpoint)};
    const std::int64_t step = point.data.engine.stepping.step_count;
    if (point.data.run.stage != last_stage || step <= 0) continue;
    if (between_solves) {  // the checkpoint's step must hold the forces of an earlier solve
      REQUIRE(point.data.run.coupling);
      const std::int64_t since = step - point.data.run.coupling->last_solve_step;
      if (since <= 0 || since >= in.coupling.solve_interval) continue;
    }
    found = std::move(whole);
    restart = std::move(point);
    break;
  }
  INFO("checkpoint intervals tried: " << intervals.size());
  REQUIRE(found.has_value());
  const Outcome& whole = *found;
  if (remesh_pending) {  // a background remesh is in flight at the checkpoint
    const sim::CoupledFlowState& c = restart->data.run.coupling.value();
    const std::int64_t step = restart->data.engine.stepping.step_count;
    REQUIRE(c.pending);
    CHECK(c.pending->step < step);
    CHECK(c.pending_swap_step > step);
  }
  const Outcome resumed = run(in, "run_restart", last_stage, &*restart);
  REQUIRE(resumed.reports.size() == 1);  // the earlier stages are not repeated
  CHECK(resumed.reports[0].name == last_stage);
  CHECK(resumed.csv == whole.csv);
  REQUIRE(resumed.packing.spheres.n() == whole.packing.spheres.n());
  CHECK(resumed.packing.box.lo == whole.packing.box.lo);
  CHECK(resumed.packing.box.hi == whole.packing.box.hi);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < whole.packing.spheres.n(); ++i)
    differ += resumed.packing.spheres.position[i] != whole.packing.spheres.position[i] ||
              resumed.packing.spheres.id[i] != whole.packing.spheres.id[i];
  CHECK(differ == 0);
}

}  // namespace

TEST_CASE("restart: a flow stage continues bit for bit (held forces, compressible fluid)", "[sim][restart]") {
  TempDir dir;
  sim::RunSettings in = settings(dir);
  in.dem.threads = GENERATE(1, 2);  // exact for a given thread count
  INFO("threads: " << in.dem.threads);
  in.coupling.solve_interval = 3;            // the checkpoint falls between solves
  in.coupling.bulk_modulus = 2e9;            // pressures carried from step to step and across remeshes
  in.coupling.remesh_displacement = 0.01;    // several remeshes before and after the checkpoint
  in.stages.push_back(stage("settle", sim::StageKind::settle));
  sim::StageParams inject = injection_stage();
  inject.duration = 6e-4;
  inject.record_interval = 7;
  in.stages.push_back(inject);
  check_restart(in, "inject", {302, 301, 304, 305, 307, 308}, true);
}

TEST_CASE("restart: a background remesh in flight at the checkpoint is rebuilt and put in place at the same step",
          "[sim][restart]") {
  TempDir dir;
  sim::RunSettings in = settings(dir);
  in.coupling.remesh_interval = 100;   // remeshes due at known steps of the stage
  in.coupling.background_remesh = 40;  // each put in place 40 steps after it was due
  sim::StageParams inject = injection_stage();
  inject.duration = 5e-4;
  inject.record_interval = 5;
  in.stages.push_back(inject);
  check_restart(in, "inject", {220}, false, true);  // due at 200, in place at 240
}

TEST_CASE("restart: a consolidation continues bit for bit with its records and reference", "[sim][restart]") {
  TempDir dir;
  sim::RunSettings in = settings(dir);
  sim::StageParams c = stage("consolidate", sim::StageKind::consolidation);
  c.pressure[z_max].imposed_pressure = true;
  c.load = 10e3;
  c.duration = 5e-4;
  c.record_interval = 10;
  c.layers = 4;
  in.stages.push_back(c);
  check_restart(in, "consolidate", {250, 200, 150, 120});
}

TEST_CASE("restart: a settle stage continues bit for bit", "[sim][restart]") {
  TempDir dir;
  sim::RunSettings in = settle_settings(dir);
  check_restart(in, "settle", {150});  // not a multiple of the check interval (200): crossed, not hit
}

TEST_CASE("restart: a checkpoint of another scenario is refused, naming the file and the stages", "[sim][restart]") {
  TempDir dir;
  sim::RunSettings in = settle_settings(dir);
  in.output.checkpoint_interval = 100;
  run(in, "run", "");
  const std::string checkpoint = dir.file("run_checkpoint.h5");
  const sim::RestartPoint restart{checkpoint, sim::read_run_checkpoint(checkpoint)};
  in.stages[1].name = "compress";
  try {
    run(in, "again", "", &restart);
    FAIL("a checkpoint of stage 'settle' restarted a scenario whose stage 2 is 'compress'");
  } catch (const InputError& e) {
    const std::string m = e.what();
    CHECK_THAT(m, Catch::Contains(checkpoint));
    CHECK_THAT(m, Catch::Contains("'settle'"));
    CHECK_THAT(m, Catch::Contains("'compress'"));
  }
}

TEST_CASE("restart: checkpoint_interval 0 writes no checkpoint", "[sim][restart]") {
  TempDir dir;
  sim::RunSettings in = settle_settings(dir);
  in.output.checkpoint_interval = 0;
  run(in, "run", "");
  CHECK_FALSE(std::filesystem::exists(dir.file("run_checkpoint.h5")));
}

TEST_CASE("stages: the packing text file holds the same final state as the packing file", "[sim]") {
  TempDir dir;
  sim::RunSettings in = settle_settings(dir);
  in.output.write_text = true;
  const Outcome o = run(in, "run", "");
  const particles::Packing text = io::read_packing_any(dir.file("run_packing.txt"));
  REQUIRE(text.spheres.n() == o.packing.spheres.n());
  Real worst = 0;
  for (std::size_t i = 0; i < text.spheres.n(); ++i)
    worst = std::max(worst, (text.spheres.position[i] - o.packing.spheres.position[i]).norm());
  CHECK(worst <= 1e-15);  // text with 17 significant digits: the same doubles
  CHECK(text.box.hi.z() == o.packing.box.hi.z());
}
