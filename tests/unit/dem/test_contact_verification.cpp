// Verification of the contact law against analytic truths (docs/model.md section 1).
#include "dem/engine.hpp"
#include "dem/measures.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace p2f;
using namespace p2f::dem;
using Catch::Detail::Approx;

namespace {

constexpr Real radius = 1e-3;

particles::Material glass(Real friction_deg = 30.0) {
  particles::Material m;
  m.density = 2500.0;
  m.young_modulus = 1e8;
  m.stiffness_ratio = 0.5;
  m.friction_angle = friction_deg * std::numbers::pi / 180.0;
  return m;
}

Box cube(Real edge) { return Box{Vec3::Zero(), Vec3::Constant(edge)}; }

/// Index of the sphere with id `pid` (the engine reorders spheres spatially).
std::size_t index_of(const DemEngine& e, ParticleId pid) {
  return static_cast<std::size_t>(e.particles().find(pid));
}

}  // namespace

TEST_CASE("dem: head-on collision lasts pi sqrt(m*/K_n), restitution 1 and energy conserved without damping", "[dem]") {
  particles::ParticleSet s;
  const Real v0 = 0.1;
  s.add(Vec3(0.008, 0.01, 0.01), radius);
  s.add(Vec3(0.008 + 2 * radius + 1e-5, 0.01, 0.01), radius);
  s.velocity[0] = Vec3(v0, 0, 0);
  s.velocity[1] = Vec3(-v0, 0, 0);
  const particles::Material mat = glass();
  const Real m = mat.density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const Real kn = 2.0 * mat.young_modulus * radius * radius / (2 * radius);  // eq. 3
  const Real duration = std::numbers::pi * std::sqrt(0.5 * m / kn);
  DemParams p;
  p.damping = 0.0;
  p.time_step = duration / 4000.0;
  DemEngine e(std::move(s), cube(0.02), mat, p);
  const Real e0 = e.energy().total();
  std::int64_t in_contact = 0;
  for (int k = 0; k < 20000; ++k) {
    REQUIRE(e.step().ok());
    if (e.n_contacts() > 0) ++in_contact;
  }
  const std::size_t a = index_of(e, 0), b = index_of(e, 1);
  const Real v_after = e.particles().velocity[b][0] - e.particles().velocity[a][0];
  // Duration from the count of steps in contact: +-1 step (1/4000) against the 1 % asked.
  CHECK(static_cast<Real>(in_contact) * p.time_step == Approx(duration).epsilon(0.01));
  CHECK(static_cast<Real>(in_contact) * p.time_step == Approx(duration).epsilon(1e-3));
  // Restitution and energy: leapfrog is symplectic, so the linear spring returns the energy up
  // to O((omega dt)^2) at contact entry and exit, ~1e-7 here.
  CHECK(v_after / (2 * v0) == Approx(1.0).epsilon(1e-6));
  CHECK(e.energy().total() == Approx(e0).epsilon(1e-6));
  CHECK(e.particles().angular_velocity[a].norm() == 0.0);
}

TEST_CASE("dem: a sphere pushed along a wall rolls without slip below 7/2 tan(phi) F_n and slides above", "[dem]") {
  // Force F at the centre, pressing force N: rolling without slip needs a friction force
  // 2F/7 (solid sphere, I = 2/5 m R^2), so the contact sticks while 2F/7 <= tan(phi) N and the
  // sphere accelerates at 5F/(7m); beyond, it slides with a = (F - tan(phi) N)/m.
  const particles::Material mat = glass(20.0);
  const Real mu = std::tan(mat.friction_angle);
  const Real m = mat.density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const Real normal = 1e-2;  // [N]
  for (Real ratio : {0.3, 2.0}) {  // F = ratio x (7/2) mu N
    const Real push = ratio * 3.5 * mu * normal;
    particles::ParticleSet s;
    // At the static overlap N / K_n (K_n = 2 E R against a wall): no normal oscillation.
    s.add(Vec3(0.01, 0.01, radius - normal / (2.0 * mat.young_modulus * radius)), radius);
    s.external_force[0] = Vec3(push, 0, -normal);
    DemParams p;
    p.damping = 0.0;
    p.time_step = 1e-7;
    WallParams w;
    w.friction_angle = mat.friction_angle;
    DemEngine e(std::move(s), cube(0.02), mat, p, w);
    for (int k = 0; k < 4000; ++k) REQUIRE(e.step().ok());
    // Acceleration by least squares on v_x(t) over 20 000 steps (~60 periods of the undamped
    // tangential oscillation that the sudden load leaves).
    Real st = 0, sv = 0, stt = 0, stv = 0;
    const int n_fit = 20000;
    for (int k = 0; k < n_fit; ++k) {
      REQUIRE(e.step().ok());
      const Real t = e.time(), v = e.particles().velocity[0][0];
      st += t, sv += v, stt += t * t, stv += t * v;
    }
    const Real a = (n_fit * stv - st * sv) / (n_fit * stt - st * st);
    const auto& sp = e.particles();
    const Real slip = sp.velocity[0][0] - radius * sp.angular_velocity[0][1];  // contact point x velocity
    const Real friction = e.wall_contacts().shear[0].norm() / (mu * e.walls().force[z_min]);
    INFO("ratio " << ratio << ", a = " << a << ", slip " << slip << ", v " << sp.velocity[0][0]
                  << ", |F_t| / (tan(phi) F_n) = " << friction);
    // 1 %: the fitted oscillation residue and the lever R - d/2 instead of R (d/R ~ 1e-4).
    if (ratio < 1.0) {
      CHECK(a == Approx(5.0 * push / (7.0 * m)).epsilon(0.01));
      // The sudden load leaves an undamped tangential oscillation around 2F/7 = 0.3 tan(phi) N:
      // it peaks at twice that, still inside the cone, and the contact point does not drift.
      CHECK(friction < 0.9);
      CHECK(std::abs(slip) < 0.05 * sp.velocity[0][0]);
    } else {
      CHECK(a == Approx((push - mu * normal) / m).epsilon(0.01));
      CHECK(friction == Approx(1.0).epsilon(1e-3));
      CHECK(slip > 0.3 * sp.velocity[0][0]);
    }
  }
}

TEST_CASE("dem: oblique impact on a frictional wall in gross sliding matches the impulse solution", "[dem]") {
  // Sliding throughout the contact (v_t > 7 mu v_n): normal velocity reversed (e = 1), tangential
  // velocity reduced by 2 mu v_n, spin 5 mu v_n / R (tangential impulse mu x 2 m v_n).
  const particles::Material mat = glass(10.0);
  const Real mu = std::tan(mat.friction_angle);
  const Real vn = 0.1, vt = 20.0 * mu * vn;
  particles::ParticleSet s;
  s.add(Vec3(0.01, 0.01, radius + 2e-6), radius);
  s.velocity[0] = Vec3(vt, 0, -vn);
  DemParams p;
  p.damping = 0.0;
  p.time_step = 2e-9;
  WallParams w;
  w.friction_angle = mat.friction_angle;
  DemEngine e(std::move(s), cube(0.02), mat, p, w);
  bool touched = false;
  for (int k = 0; k < 40000; ++k) {
    REQUIRE(e.step().ok());
    touched = touched || e.n_wall_contacts() > 0;
    if (touched && e.n_wall_contacts() == 0) break;
  }
  REQUIRE(touched);
  const auto& sp = e.particles();
  // 0.5 %: the lever arm is R - d/2 instead of R (d/R ~ 1e-3) and +-1 step at entry and exit.
  CHECK(sp.velocity[0][2] == Approx(vn).epsilon(5e-3));
  CHECK(sp.velocity[0][0] == Approx(vt - 2.0 * mu * vn).epsilon(5e-3));
  CHECK(sp.angular_velocity[0][1] == Approx(5.0 * mu * vn / radius).epsilon(5e-3));
}

TEST_CASE("dem: a sphere resting on a wall under gravity carries m g", "[dem]") {
  const particles::Material mat = glass();
  particles::ParticleSet s;
  s.add(Vec3(0.01, 0.01, radius), radius);
  DemParams p;
  p.gravity = Vec3(0, 0, -9.81);
  p.damping = 0.3;
  DemEngine e(std::move(s), cube(0.02), mat, p);
  REQUIRE(e.run(20000).ok());
  const Real m = e.particles().mass[0];
  const DemMeasures meas = measure(e);
  // Damped to rest: the residual oscillation is below 1e-9 relative after 20 000 steps.
  CHECK(e.walls().force[z_min] == Approx(m * 9.81).epsilon(1e-9));
  CHECK(e.wall_contacts().overlap[0] > 0.0);
  CHECK(meas.wall_stress[z_min] * meas.box.size()[0] * meas.box.size()[1] == Approx(m * 9.81).epsilon(1e-9));
  CHECK(meas.unbalanced_force < 1e-9);
  CHECK(e.walls().force[z_max] == 0.0);
}
