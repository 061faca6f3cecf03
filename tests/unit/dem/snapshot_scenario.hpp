#pragma once
// The scenario of the snapshot and checkpoint tests (tests/unit/dem/test_engine_state.cpp,
// tests/unit/io/test_checkpoint_file.cpp): every piece of engine state matters in it.
#include "dem/engine.hpp"
#include "particles/loose_cloud.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>

namespace p2f::dem::test {

/// 300 bidisperse spheres (0.5-0.63 mm and 1-1.2 mm: the broad phase has two levels) falling under
/// gravity into a box closed by stress-controlled walls (x_min fixed, z_min moving outward),
/// with damping, sphere and wall friction: contacts build up shear history, the walls carry
/// servo state and the Verlet lists are rebuilt as the sample compacts.
inline DemEngine snapshot_scenario(int threads) {
  particles::PsdParams psd;
  psd.kind = particles::PsdKind::bidisperse;
  psd.fine_mass_ratio = 0.3;
  psd.coarse_diameter_min = 1.0e-3;
  psd.coarse_diameter_max = 1.2e-3;
  particles::LooseCloudParams c;
  c.n = 300;
  c.seed = 3;
  c.porosity = 0.55;
  particles::Packing p = particles::make_loose_cloud(psd, c);
  particles::Material mat;
  mat.friction_angle = 0.4;
  DemParams params;
  params.gravity = Vec3(0, 0, -9.81);
  params.damping = 0.1;
  params.threads = threads;
  WallParams w;
  for (auto& f : w.faces) {
    f.mode = WallMode::stress;
    f.target_stress = 1e4;
    f.max_velocity = 1.0;
  }
  w.faces[x_min].mode = WallMode::fixed;
  w.faces[z_min].mode = WallMode::velocity;
  w.faces[z_min].velocity = -0.05;
  w.friction_angle = 0.2;
  return DemEngine(std::move(p.spheres), p.box, mat, params, w);
}

/// Steps between two updates of the external forces (a fluid solve every few DEM steps): the
/// forces of the last update before half_run must carry over a restart at half_run.
inline constexpr std::int64_t force_interval = 7;

/// What a fluid coupling would do every force_interval steps: a force on every fifth sphere (by
/// id), varying with the step and the sphere, a few tenths of a fine sphere's weight [N].
inline void set_external_forces(DemEngine& e) {
  if (e.step_count() % force_interval != 0) return;
  particles::ParticleSet& s = e.particles();
  const double k = static_cast<double>(e.step_count());
  for (std::size_t i = 0; i < s.n(); ++i) {
    const double id = static_cast<double>(s.id[i]);
    s.external_force[i] = s.id[i] % 5 == 0 ? Vec3(5e-7 * std::sin(0.01 * k + id), 3e-7 * std::cos(0.02 * k), 2e-7)
                                           : Vec3::Zero();
  }
}

/// `n` steps, each after set_external_forces(); every step must succeed.
inline void advance(DemEngine& e, std::int64_t n) {
  for (std::int64_t k = 0; k < n; ++k) {
    set_external_forces(e);
    const Status s = e.step();
    INFO(s.message);
    REQUIRE(s.ok());
  }
}

/// Steps of the first leg; the tests compare 2 N uninterrupted steps with N + N.
inline constexpr std::int64_t half_run = 1500;
static_assert(half_run % force_interval != 0, "the restart must fall between two force updates");

}  // namespace p2f::dem::test
