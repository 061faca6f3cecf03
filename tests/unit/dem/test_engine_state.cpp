// Engine snapshots: a run interrupted by snapshot -> destroy -> restore continues bit for bit.
#include "dem/engine.hpp"
#include "dem/engine_state.hpp"
#include "snapshot_scenario.hpp"

#include "core/error.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <optional>

using namespace p2f;
using namespace p2f::dem;
using p2f::dem::test::advance;
using p2f::dem::test::half_run;
using p2f::dem::test::snapshot_scenario;
using Catch::Detail::Approx;

namespace {

/// Checks, field by field with == on doubles, what the task asks to be identical, then every
/// other field of the state bit for bit.
void check_identical(const DemEngine& a, const DemEngine& b) {
  const particles::ParticleSet& p = a.particles();
  const particles::ParticleSet& q = b.particles();
  REQUIRE(p.n() == q.n());
  bool positions = true, velocities = true, spins = true, ids = true;
  for (std::size_t i = 0; i < p.n(); ++i) {
    ids = ids && p.id[i] == q.id[i];
    positions = positions && p.position[i] == q.position[i];
    velocities = velocities && p.velocity[i] == q.velocity[i];
    spins = spins && p.angular_velocity[i] == q.angular_velocity[i];
  }
  CHECK(ids);
  CHECK(positions);
  CHECK(velocities);
  CHECK(spins);
  CHECK(a.contacts().first == b.contacts().first);
  CHECK(a.contacts().shear == b.contacts().shear);
  CHECK(a.wall_contacts().shear == b.wall_contacts().shear);
  CHECK(a.walls().box.lo == b.walls().box.lo);
  CHECK(a.walls().box.hi == b.walls().box.hi);
  CHECK(a.walls().velocity == b.walls().velocity);
  CHECK(a.time() == b.time());
  CHECK(a.step_count() == b.step_count());
  CHECK(a.time_step() == b.time_step());
  const EnergyBalance e = a.energy(), f = b.energy();
  CHECK(e.kinetic == f.kinetic);
  CHECK(e.elastic == f.elastic);
  CHECK(e.potential == f.potential);
  CHECK(e.initial == f.initial);
  CHECK(e.work_in == f.work_in);
  CHECK(first_difference(a.snapshot(), b.snapshot()) == "");
}

/// Shear history, servo state and external forces that a restart must carry: touching slots
/// with nonzero shear, walls in contact and moving, spheres with an external force.
void require_history(const DemEngine& e) {
  const PairContacts& c = e.contacts();
  std::size_t sheared = 0;
  for (std::size_t s = 0; s < c.size(); ++s) sheared += c.overlap[s] > 0.0 && c.shear[s].norm() > 0.0;
  INFO("contacts " << e.n_contacts() << ", sheared " << sheared << ", wall contacts " << e.n_wall_contacts());
  REQUIRE(sheared > 100);
  REQUIRE(e.n_wall_contacts() > 10);
  REQUIRE(std::any_of(e.walls().velocity.begin(), e.walls().velocity.end(), [](Real v) { return v != 0.0; }));
  const auto& f = e.particles().external_force;
  REQUIRE(std::any_of(f.begin(), f.end(), [](const Vec3& v) { return v.squaredNorm() > 0.0; }));
}

}  // namespace

TEST_CASE("dem: a run snapshotted, destroyed and restored continues bit-identically at 1 and 2 threads", "[dem]") {
  for (int threads : {1, 2}) {
    INFO("threads " << threads);
    DemEngine whole = snapshot_scenario(threads);
    advance(whole, 2 * half_run);

    std::optional<DemEngine> first = snapshot_scenario(threads);
    advance(*first, half_run);
    require_history(*first);
    const std::int64_t rebuilds_at_snapshot = first->n_rebuilds();
    EngineState snapshot = first->snapshot();
    first.reset();
    DemEngine resumed = DemEngine::restore(std::move(snapshot));
    advance(resumed, half_run);

    // The history crossed neighbour-list rebuilds after the restart.
    CHECK(resumed.n_rebuilds() > rebuilds_at_snapshot + 2);
    check_identical(whole, resumed);
  }
}

TEST_CASE("dem: restoring a snapshot gives back the same snapshot", "[dem]") {
  DemEngine e = snapshot_scenario(1);
  advance(e, 200);
  const EngineState s = e.snapshot();
  const DemEngine restored = DemEngine::restore(s);
  CHECK(first_difference(restored.snapshot(), s) == "");
  CHECK(restored.n_contacts() == e.n_contacts());
  CHECK(restored.critical_time_step() == e.critical_time_step());
  CHECK(restored.margin() == e.margin());
}

TEST_CASE("dem: a snapshot restored with another thread count continues on the same trajectory", "[dem]") {
  DemEngine whole = snapshot_scenario(1);
  advance(whole, 600);
  DemEngine first = snapshot_scenario(1);
  advance(first, 300);
  EngineState s = first.snapshot();
  s.params.threads = 2;
  DemEngine resumed = DemEngine::restore(std::move(s));
  advance(resumed, 300);
  EngineState a = whole.snapshot(), b = resumed.snapshot();
  CHECK(b.params.threads == 2);
  b.params.threads = 1;
  // The energy sums of the stability checks are OpenMP reductions, rounded differently for
  // another thread count; the trajectory is not.
  CHECK(b.energy.step_kinetic == Approx(a.energy.step_kinetic).epsilon(1e-12));
  CHECK(b.energy.work_in == Approx(a.energy.work_in).epsilon(1e-9));
  b.energy = a.energy;
  CHECK(first_difference(a, b) == "");
}

TEST_CASE("dem: first_difference names the first field that differs, bit for bit", "[dem]") {
  DemEngine e = snapshot_scenario(1);
  advance(e, 100);
  const EngineState s = e.snapshot();
  EngineState t = s;
  CHECK(first_difference(s, t) == "");
  REQUIRE(t.pairs.size() > 3);
  t.pairs.shear[3].x() = std::nextafter(t.pairs.shear[3].x(), 1.0);
  CHECK(first_difference(s, t) == "pairs.shear[3]");
  t = s;
  t.walls.velocity[z_max] = -t.walls.velocity[z_max];
  CHECK(first_difference(s, t) == "walls.velocity[5]");
  t = s;
  t.energy.work_in = s.energy.work_in == 0.0 ? -0.0 : 0.0;
  CHECK(first_difference(s, t) == "energy.work_in");
  t = s;
  t.verlet.needs_rebuild = !t.verlet.needs_rebuild;
  CHECK(first_difference(s, t) == "verlet.needs_rebuild");
  t = s;
  t.wall_contacts.shear.pop_back();
  CHECK_THAT(first_difference(s, t), Catch::StartsWith("wall_contacts.shear (size"));
}

TEST_CASE("dem: restoring an inconsistent snapshot is an input error naming the field", "[dem]") {
  DemEngine e = snapshot_scenario(1);
  advance(e, 100);
  const EngineState s = e.snapshot();
  REQUIRE(s.pairs.size() > 3);
  EngineState t = s;
  t.pairs.by_second[0] = t.pairs.by_second[1];
  CHECK_THROWS_WITH(DemEngine::restore(t), Catch::Contains("pairs.by_second[0]") && Catch::Contains("as the slots define"));
  t = s;
  t.pairs.second[2] = static_cast<Index>(s.spheres.n());
  CHECK_THROWS_WITH(DemEngine::restore(t), Catch::Contains("pairs (first, second)[2]"));
  t = s;
  std::swap(t.pairs.first[1], t.pairs.first[2]);
  std::swap(t.pairs.second[1], t.pairs.second[2]);
  CHECK_THROWS_AS(DemEngine::restore(t), InputError);
  t = s;
  t.wall_contacts.wall[0] = n_walls;
  CHECK_THROWS_WITH(DemEngine::restore(t), Catch::Contains("wall_contacts (particle, wall)[0]"));
  t = s;
  t.spheres.radius[7] = 0.0;
  CHECK_THROWS_WITH(DemEngine::restore(t), Catch::Contains("spheres.radius[7]"));
  t = s;
  t.verlet.reference_radius.pop_back();
  CHECK_THROWS_WITH(DemEngine::restore(t), Catch::Contains("verlet.reference_radius"));
  t = s;
  t.spheres.id[1] = t.spheres.id[0];
  CHECK_THROWS_WITH(DemEngine::restore(t), Catch::Contains("spheres.id") && Catch::Contains("unique"));
  t = s;
  t.stepping.time_step = 0.0;
  CHECK_THROWS_WITH(DemEngine::restore(t), Catch::Contains("stepping.time_step = 0"));
  t = s;
  t.params.damping = 2.0;
  CHECK_THROWS_WITH(DemEngine::restore(t), Catch::Contains("dem.damping"));
}
