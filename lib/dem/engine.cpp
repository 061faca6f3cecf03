#include "dem/engine.hpp"

#include "dem/detail/contact_kernels.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

namespace p2f::dem {
namespace {

/// Cundall local damping of one component: F (1 - lambda sign(F v)), with v the velocity at
/// mid-step (v(t - dt/2) + dt/2 F/m).
inline Real damped(Real f, Real v, Real half_dt_over_mass, Real lambda) {
  const Real v_mid = v + half_dt_over_mass * f;
  const Real fv = f * v_mid;
  // 1 - lambda, 1 + lambda or 1 without a branch: the sign of F v is random in a packing near
  // equilibrium, and mispredicted branches here cost 15 % of a step. The factor is the same
  // double as 1 -/+ lambda, so the result is bit for bit the branching one's.
  const Real sign = static_cast<Real>(static_cast<int>(fv < 0.0) - static_cast<int>(fv > 0.0));
  return f * (1.0 + lambda * sign);
}

/// The energy test of the stability checks: dissipation only lowers the energy, so the energy
/// held stays below the budget; twice the budget plus half the magnitudes (the leapfrog's
/// half-step velocities and first-order growth work make the balance inexact by a fraction of
/// them) is a bound that a stable run never crosses and a diverging one crosses within a few
/// steps (its energy grows geometrically).
bool exceeds_budget(Real held, Real budget, Real magnitude) {
  return held > 2.0 * std::max(budget, 0.0) + 0.5 * magnitude + std::numeric_limits<Real>::min();
}

/// Threads of an engine with `n` spheres for the setting `threads` (0: automatic). Below a few
/// thousand spheres a parallel region costs more than it saves; the results do not depend on
/// the thread count, so the automatic choice is free to differ.
int thread_count(int threads, std::size_t n) {
  return threads > 0 ? threads : (n < 4096 ? 1 : omp_get_max_threads());
}

}  // namespace

DemEngine::DemEngine(particles::ParticleSet spheres, const Box& box, const particles::Material& material,
                     const DemParams& params, const WallParams& walls)
    : spheres_(std::move(spheres)), material_(material), params_(params), wall_params_(walls) {
  material_.validate();
  params_.validate();
  wall_params_.validate();
  if (!box.is_valid()) throw InputError("dem: the box must have positive, finite edges");
  if (spheres_.empty()) throw InputError("dem: no spheres");
  for (std::size_t i = 0; i < spheres_.n(); ++i) {
    const Vec3& x = spheres_.position[i];
    if (!((x.array() >= box.lo.array()).all() && (x.array() <= box.hi.array()).all()) ||
        !(spheres_.radius[i] > 0.0)) {
      throw InputError(fmt::format("dem: sphere id {} at ({}, {}, {}) with radius {} is not a sphere "
                                   "of positive radius centred inside the box",
                                   spheres_.id[i], x[0], x[1], x[2], spheres_.radius[i]));
    }
  }
  threads_ = thread_count(params_.threads, spheres_.n());
  walls_.box = box;
  spheres_.set_density(material_.density);
  sort_spatially();
  rebuild();
  // A force pass without time increment measures the contacts present at the start (their
  // stiffness sets the first time step; their energy is the initial elastic energy).
  const auto& law = detail::kernels_of(params_.contact_law);
  detail::ForceInput in = force_input();
  in.dt = 0.0;
  law.sphere_sphere(in, pairs_);
  law.sphere_wall(in, wall_slots_);
  update_time_step();
  step_kinetic_ = kinetic_energy();
  initial_potential_ = potential_energy();
  step_potential_ = initial_potential_;
  const EnergyBalance e = energy();
  initial_energy_ = e.kinetic + e.elastic;
}

DemEngine DemEngine::restore(EngineSnapshot snapshot) {
  snapshot.validate();
  DemEngine e;
  e.spheres_ = std::move(snapshot.spheres);
  e.material_ = snapshot.material;
  e.params_ = snapshot.params;
  e.wall_params_ = snapshot.wall_params;
  e.walls_ = snapshot.walls;
  e.pairs_ = std::move(snapshot.pairs);
  e.wall_slots_ = std::move(snapshot.wall_contacts);
  e.broad_phase_ = snapshot.broad_phase;
  e.threads_ = thread_count(e.params_.threads, e.spheres_.n());
  VerletState& v = snapshot.verlet;
  e.margin_ = v.margin;
  e.min_radius_ = v.min_radius;
  e.needs_rebuild_ = v.needs_rebuild;
  e.reference_position_ = std::move(v.reference_position);
  e.reference_radius_ = std::move(v.reference_radius);
  e.reference_box_ = v.reference_box;
  e.max_travel_ = v.max_travel;
  e.initial_energy_ = snapshot.energy.initial;
  e.initial_potential_ = snapshot.energy.initial_potential;
  e.work_in_ = snapshot.energy.work_in;
  e.step_kinetic_ = snapshot.energy.step_kinetic;
  e.step_potential_ = snapshot.energy.step_potential;
  e.dt_ = snapshot.time_step;
  e.time_ = snapshot.time;
  e.step_count_ = snapshot.step_count;
  e.n_rebuilds_ = snapshot.n_rebuilds;
  e.warned_time_step_ = snapshot.warned_time_step;
  e.drag_rate_ = snapshot.drag_rate;
  return e;
}

void DemEngine::require_no_forces_ahead(std::string_view what) const {
  if (contact_forces_ready_)
    throw RunError(fmt::format("dem: {} between compute_contact_forces() and step(): the contact forces of "
                               "step {} were computed ahead (and their tangential history advanced) for the "
                               "state before it",
                               what, step_count_));
}

EngineSnapshot DemEngine::snapshot() const {
  require_no_forces_ahead("snapshot");
  EngineSnapshot s;
  s.spheres = spheres_;
  s.material = material_;
  s.params = params_;
  s.wall_params = wall_params_;
  s.walls = walls_;
  s.pairs = pairs_;
  s.wall_contacts = wall_slots_;
  s.broad_phase = broad_phase_;
  s.verlet = {reference_position_, reference_radius_, reference_box_, max_travel_, margin_, min_radius_, needs_rebuild_};
  s.energy = {initial_energy_, initial_potential_, work_in_, step_kinetic_, step_potential_};
  s.time_step = dt_;
  s.time = time_;
  s.step_count = step_count_;
  s.n_rebuilds = n_rebuilds_;
  s.warned_time_step = warned_time_step_;
  s.drag_rate = drag_rate_;
  return s;
}

void DemEngine::sort_spatially() {
  // Cells of one mean diameter, visited x fastest: neighbours in space become neighbours in
  // memory (the contact passes then read nearby cache lines).
  const Real mean_r = std::accumulate(spheres_.radius.begin(), spheres_.radius.end(), 0.0) / spheres_.n();
  const Vec3 size = walls_.box.size();
  std::array<std::int64_t, 3> dims{};
  for (int a = 0; a < 3; ++a) dims[static_cast<std::size_t>(a)] = std::max<std::int64_t>(1, static_cast<std::int64_t>(size[a] / (2.0 * mean_r)));
  std::vector<std::int64_t> key(spheres_.n());
  for (std::size_t i = 0; i < spheres_.n(); ++i) {
    std::array<std::int64_t, 3> c{};
    for (int a = 0; a < 3; ++a) {
      const auto d = dims[static_cast<std::size_t>(a)];
      c[static_cast<std::size_t>(a)] = std::clamp<std::int64_t>(static_cast<std::int64_t>((spheres_.position[i][a] - walls_.box.lo[a]) / size[a] * d), 0, d - 1);
    }
    key[i] = (c[2] * dims[1] + c[1]) * dims[0] + c[0];
  }
  std::vector<std::size_t> order(spheres_.n());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  spheres_.permute(order);
}

void DemEngine::rebuild() {
  min_radius_ = *std::min_element(spheres_.radius.begin(), spheres_.radius.end());
  margin_ = params_.verlet_margin * min_radius_;
  const CandidatePairs candidates =
      find_candidate_pairs(spheres_.position, spheres_.radius, margin_, threads_, &broad_phase_);
  pairs_.reset(candidates, spheres_.n());
  std::vector<Index> wp;
  std::vector<int> ww;
  for (std::size_t i = 0; i < spheres_.n(); ++i) {
    for (int w = 0; w < n_walls; ++w) {
      const Real gap = wall_sign(w) * (wall_coordinate(w, walls_.box) - spheres_.position[i][wall_axis(w)]);
      if (gap < spheres_.radius[i] + margin_) {
        wp.push_back(static_cast<Index>(i));
        ww.push_back(w);
      }
    }
  }
  wall_slots_.reset(wp, ww, spheres_.n());
  reference_position_ = spheres_.position;
  reference_radius_ = spheres_.radius;
  reference_box_ = walls_.box;
  max_travel_ = 0.0;
  needs_rebuild_ = false;
  ++n_rebuilds_;
}

Real DemEngine::critical_time_step() const {
  const std::size_t n = spheres_.n();
  std::vector<Real> kn(n, 0.0), kr(n, 0.0);
  const Real alpha = material_.stiffness_ratio;
  for (std::size_t s = 0; s < pairs_.size(); ++s) {
    if (pairs_.overlap[s] <= 0.0) continue;
    const std::size_t i = static_cast<std::size_t>(pairs_.first[s]);
    const std::size_t j = static_cast<std::size_t>(pairs_.second[s]);
    const Real k = pairs_.stiffness[s];
    const Real kmax = std::max(k, alpha * k);
    kn[i] += kmax;
    kn[j] += kmax;
    const Real li = spheres_.radius[i] - 0.5 * pairs_.overlap[s];
    const Real lj = spheres_.radius[j] - 0.5 * pairs_.overlap[s];
    kr[i] += alpha * k * li * li;
    kr[j] += alpha * k * lj * lj;
  }
  for (std::size_t s = 0; s < wall_slots_.size(); ++s) {
    if (wall_slots_.overlap[s] <= 0.0) continue;
    const std::size_t i = static_cast<std::size_t>(wall_slots_.particle[s]);
    const Real k = wall_slots_.stiffness[s];
    kn[i] += std::max(k, alpha * k);
    const Real l = spheres_.radius[i] - 0.5 * wall_slots_.overlap[s];
    if (wall_params_.friction_angle > 0.0) kr[i] += alpha * k * l * l;
  }
  Real dt = std::numeric_limits<Real>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    if (kn[i] > 0.0) dt = std::min(dt, std::sqrt(spheres_.mass[i] / kn[i]));
    if (kr[i] > 0.0) dt = std::min(dt, std::sqrt(spheres_.inertia[i] / kr[i]));
  }
  if (std::isfinite(dt)) return dt;
  return min_radius_ * std::sqrt(material_.density / material_.young_modulus);
}

void DemEngine::set_drag_rate(Real lambda) {
  if (!(lambda >= 0) || !std::isfinite(lambda))
    throw RunError(fmt::format("dem: drag rate {} 1/s (must be finite and >= 0)", lambda));
  drag_rate_ = lambda;
  update_time_step();
}

Real DemEngine::stable_time_step() const {
  const Real critical = critical_time_step();
  // The contacts' frequency is at most omega = sqrt(2) / critical (Gershgorin: a sphere's
  // stiffness row sums to 2 sum K), where leapfrog with the drag is stable below
  // L = (2 / omega)(sqrt(1 + zeta^2) - zeta), zeta = lambda / (2 omega). The stable step is
  // L / sqrt(2): the same margin on the drag as critical keeps on the contacts (it is L / sqrt(2)
  // without drag), so the automatic step is time_step_safety x that with or without a fluid.
  const Real zeta = drag_rate_ * critical / (2.0 * std::numbers::sqrt2);
  return critical * (std::sqrt(1.0 + zeta * zeta) - zeta);
}

void DemEngine::update_time_step() {
  const Real critical = stable_time_step();
  if (params_.time_step > 0.0) {
    dt_ = params_.time_step;
    if (dt_ > critical && !warned_time_step_) {
      spdlog::warn("dem: time step {:.4g} s is {:.3g} x the critical estimate {:.4g} s; the run is "
                   "likely unstable (the stability checks will stop it)",
                   dt_, dt_ / critical, critical);
      warned_time_step_ = true;
    }
  } else {
    dt_ = params_.time_step_safety * critical;
  }
}

void DemEngine::contact_pass() {
  if (needs_rebuild_) rebuild();
  const auto& law = detail::kernels_of(params_.contact_law);
  const detail::ForceInput in = force_input();
  law.sphere_sphere(in, pairs_);
  law.sphere_wall(in, wall_slots_);
}

void DemEngine::compute_contact_forces() {
  contact_pass();
  gather_contact_forces();
  contact_forces_ready_ = true;
}

Status DemEngine::step() {
  // Called ahead (compute_contact_forces), the slots were summed per sphere then; otherwise the
  // sums are taken inside the integration's loop (one pass over the spheres, not two).
  const bool gathered = contact_forces_ready_;
  if (!gathered) contact_pass();
  contact_forces_ready_ = false;
  integrate(gathered);
  move_walls();
  time_ += dt_;
  ++step_count_;
  const Real budget = initial_energy_ + work_in_;
  const Real potential = step_potential_ - initial_potential_;
  if (!std::isfinite(step_kinetic_) || exceeds_budget(step_kinetic_ + potential, budget, step_kinetic_ + std::abs(potential))) {
    return {StatusCode::unstable,
            fmt::format("dem: unstable at step {} (t = {:.6g} s): kinetic energy {:.4g} J exceeds twice "
                        "the energy put in ({:.4g} J); time step {:.4g} s = {:.3g} x the critical "
                        "estimate {:.4g} s. Reduce dem.time_step or dem.time_step_safety.",
                        step_count_, time_, step_kinetic_, budget, dt_, dt_ / stable_time_step(),
                        stable_time_step())};
  }
  if (step_count_ % params_.check_interval == 0) {
    Status s = check_stability();
    if (!s.ok()) return s;
    update_time_step();
  }
  if (max_travel_ >= margin_) needs_rebuild_ = true;
  return {};
}

// Inlined into both loops (a call per sphere cost the dry step ~10 %).
[[gnu::always_inline]] inline void DemEngine::contact_sums(std::size_t i, Vec3& f, Vec3& t) const {
  const PairContacts& c = pairs_;
  const WallContacts& wc = wall_slots_;
  const Real r = spheres_.radius[i];
  f = Vec3::Zero();
  t = Vec3::Zero();
  // Apart slots hold zero force and moment: summing them without a branch is cheaper than a
  // mispredicted test (40 % of the slots, in no order).
  for (Index s = c.first_start[i]; s < c.first_start[i + 1]; ++s) {
    const std::size_t k = static_cast<std::size_t>(s);
    f -= c.force[k];
    t -= (r - 0.5 * c.overlap[k]) * c.moment[k];
  }
  for (Index q = c.second_start[i]; q < c.second_start[i + 1]; ++q) {
    const std::size_t k = static_cast<std::size_t>(c.by_second[static_cast<std::size_t>(q)]);
    f += c.force[k];
    t -= (r - 0.5 * c.overlap[k]) * c.moment[k];
  }
  for (Index s = wc.particle_start[i]; s < wc.particle_start[i + 1]; ++s) {
    const std::size_t k = static_cast<std::size_t>(s);
    f += wc.force[k];
    t += (r - 0.5 * wc.overlap[k]) * wc.moment[k];
  }
}

void DemEngine::gather_contact_forces() {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(spheres_.n());
  contact_force_.resize(spheres_.n());
  contact_torque_.resize(spheres_.n());
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (std::ptrdiff_t p = 0; p < n; ++p)
    contact_sums(static_cast<std::size_t>(p), contact_force_[static_cast<std::size_t>(p)], contact_torque_[static_cast<std::size_t>(p)]);
}

void DemEngine::integrate(bool gathered) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(spheres_.n());
  const Real dt = dt_;
  const Real lambda = params_.damping;
  const Vec3 g = params_.gravity;
  auto& sp = spheres_;
  Real travel2 = 0.0, growth = 0.0, kinetic = 0.0, work = 0.0, potential = 0.0;
#pragma omp parallel for schedule(static) num_threads(threads_) \
    reduction(max : travel2, growth) reduction(+ : kinetic, work, potential)
  for (std::ptrdiff_t p = 0; p < n; ++p) {
    const std::size_t i = static_cast<std::size_t>(p);
    const Real r = sp.radius[i];
    Vec3 f, t;
    if (gathered) {
      f = contact_force_[i];
      t = contact_torque_[i];
    } else {
      contact_sums(i, f, t);
    }
    const Real m = sp.mass[i], inertia = sp.inertia[i];
    const Real dt_m = dt / m, dt_i = dt / inertia;
    f += sp.external_force[i] + m * g;
    sp.force[i] = f;
    sp.torque[i] = t;
    Vec3& v = sp.velocity[i];
    Vec3& w = sp.angular_velocity[i];
    const Vec3 v_old = v;
    for (int a = 0; a < 3; ++a) {
      v[a] += dt_m * (lambda > 0.0 ? damped(f[a], v[a], 0.5 * dt_m, lambda) : f[a]);
      w[a] += dt_i * (lambda > 0.0 ? damped(t[a], w[a], 0.5 * dt_i, lambda) : t[a]);
    }
    sp.position[i] += dt * v;
    work += dt * sp.external_force[i].dot(0.5 * (v_old + v));
    kinetic += 0.5 * (m * v.squaredNorm() + inertia * w.squaredNorm());
    potential -= m * g.dot(sp.position[i]);
    travel2 = std::max(travel2, (sp.position[i] - reference_position_[i]).squaredNorm());
    growth = std::max(growth, r - reference_radius_[i]);
  }
  step_kinetic_ = kinetic;
  step_potential_ = potential;
  work_in_ += work;
  // Largest displacement plus largest growth bounds every sphere's displacement plus growth.
  max_travel_ = std::sqrt(travel2) + growth;
}

void DemEngine::move_walls() {
  walls_.force = walls_.external_force;
  walls_.stiffness.fill(0.0);
  for (std::size_t s = 0; s < wall_slots_.size(); ++s) {
    if (wall_slots_.overlap[s] <= 0.0) continue;
    const int w = wall_slots_.wall[s];
    // The particle pushes the wall outward: minus the wall force's component along -n.
    walls_.force[static_cast<std::size_t>(w)] += -wall_sign(w) * wall_slots_.force[s][wall_axis(w)];
    walls_.stiffness[static_cast<std::size_t>(w)] += wall_slots_.stiffness[s];
  }
  walls_.velocity = wall_velocities(wall_params_, walls_, dt_, 1e-3 * min_radius_);
  if (std::all_of(walls_.velocity.begin(), walls_.velocity.end(), [](Real v) { return v == 0.0; })) return;
  // Work of the walls on the spheres: the change of the sphere-wall elastic energy as the walls
  // move past the (momentarily fixed) spheres. Exact, where force x displacement would miss the
  // second-order term that a jittering servo wall accumulates.
  const auto& law = detail::kernels_of(params_.contact_law);
  const Real before = law.wall_energy_now(force_input(), wall_slots_);
  Real wall_travel = 0.0;
  for (int w = 0; w < n_walls; ++w) {
    const std::size_t k = static_cast<std::size_t>(w);
    const Real dx = walls_.velocity[k] * dt_;
    walls_.displacement[k] += dx;
    const int a = wall_axis(w);
    if (wall_is_max(w)) walls_.box.hi[a] += dx;
    else walls_.box.lo[a] -= dx;
  }
  work_in_ += law.wall_energy_now(force_input(), wall_slots_) - before;
  for (int w = 0; w < n_walls; ++w) {
    wall_travel = std::max(wall_travel, std::abs(wall_coordinate(w, walls_.box) - wall_coordinate(w, reference_box_)));
  }
  max_travel_ += wall_travel;
  if (!walls_.box.is_valid())
    throw RunError(fmt::format("dem: the walls crossed each other at step {}", step_count_));
}

Status DemEngine::run(std::int64_t n_steps, Progress* progress) {
  for (std::int64_t k = 0; k < n_steps; ++k) {
    Status s = step();
    if (!s.ok()) return s;
    if (progress && (k % 256 == 0 || k + 1 == n_steps)) progress->update(k + 1);
  }
  return check_stability();
}

Status DemEngine::check_stability() {
  const EnergyBalance e = energy();
  Real worst = 0.0;
  std::size_t worst_slot = 0;
  bool worst_is_pair = false;
  for (std::size_t s = 0; s < pairs_.size(); ++s) {
    if (pairs_.overlap[s] <= 0.0) continue;
    const Real rmin = std::min(spheres_.radius[static_cast<std::size_t>(pairs_.first[s])],
                               spheres_.radius[static_cast<std::size_t>(pairs_.second[s])]);
    if (pairs_.overlap[s] / rmin > worst) {
      worst = pairs_.overlap[s] / rmin;
      worst_slot = s;
      worst_is_pair = true;
    }
  }
  for (std::size_t s = 0; s < wall_slots_.size(); ++s) {
    const Real ratio = wall_slots_.overlap[s] / spheres_.radius[static_cast<std::size_t>(wall_slots_.particle[s])];
    if (ratio > worst) {
      worst = ratio;
      worst_is_pair = false;
    }
  }
  auto where = [&] {
    return fmt::format("at step {} (t = {:.6g} s, time step {:.4g} s = {:.3g} x the critical estimate)", step_count_,
                       time_, dt_, dt_ / stable_time_step());
  };
  if (!std::isfinite(e.total())) {
    return {StatusCode::unstable, fmt::format("dem: non-finite energy {}", where())};
  }
  if (exceeds_budget(e.total(), e.budget(), e.kinetic + e.elastic + std::abs(e.potential))) {
    return {StatusCode::unstable,
            fmt::format("dem: unstable {}: the energy {:.4g} J exceeds twice the energy put in ({:.4g} J). "
                        "Reduce dem.time_step or dem.time_step_safety.", where(), e.total(), e.budget())};
  }
  if (worst > params_.max_overlap_ratio) {
    std::string pair;
    if (worst_is_pair) {
      pair = fmt::format(" (spheres id {} and {})", spheres_.id[static_cast<std::size_t>(pairs_.first[worst_slot])],
                         spheres_.id[static_cast<std::size_t>(pairs_.second[worst_slot])]);
    }
    return {StatusCode::unstable,
            fmt::format("dem: overlap of {:.3g} x the smaller radius{} {} exceeds dem.max_overlap_ratio = {}: the "
                        "spheres are passing through each other (too soft, too fast, or too large a time step)",
                        worst, pair, where(), params_.max_overlap_ratio)};
  }
  return {};
}

Real DemEngine::kinetic_energy() const {
  Real e = 0.0;
  for (std::size_t i = 0; i < spheres_.n(); ++i) {
    e += 0.5 * spheres_.mass[i] * spheres_.velocity[i].squaredNorm() +
         0.5 * spheres_.inertia[i] * spheres_.angular_velocity[i].squaredNorm();
  }
  return e;
}

Real DemEngine::potential_energy() const {
  Real e = 0.0;
  for (std::size_t i = 0; i < spheres_.n(); ++i) e -= spheres_.mass[i] * params_.gravity.dot(spheres_.position[i]);
  return e;
}

EnergyBalance DemEngine::energy() const {
  const auto& law = detail::kernels_of(params_.contact_law);
  EnergyBalance e;
  e.kinetic = kinetic_energy();
  e.elastic = law.pair_energy(pairs_, material_.stiffness_ratio) + law.wall_energy(wall_slots_, material_.stiffness_ratio);
  e.potential = potential_energy() - initial_potential_;
  e.initial = initial_energy_;
  e.work_in = work_in_;
  return e;
}

std::size_t DemEngine::n_contacts() const {
  return static_cast<std::size_t>(std::count_if(pairs_.overlap.begin(), pairs_.overlap.end(), [](Real d) { return d > 0.0; }));
}

std::size_t DemEngine::n_wall_contacts() const {
  return static_cast<std::size_t>(std::count_if(wall_slots_.overlap.begin(), wall_slots_.overlap.end(), [](Real d) { return d > 0.0; }));
}

void DemEngine::set_friction_angle(Real phi) {
  if (!(phi >= 0.0 && phi < std::numbers::pi / 2))
    throw InputError(fmt::format("dem: friction angle {} rad must be in [0, pi/2)", phi));
  require_no_forces_ahead("set_friction_angle");
  material_.friction_angle = phi;
}

void DemEngine::scale_radii(Real factor) {
  if (!(factor > 0.0 && std::isfinite(factor))) throw RunError(fmt::format("dem: radius factor {} must be > 0", factor));
  require_no_forces_ahead("scale_radii");
  // Growth does work: the normal elastic energy it creates (exact, from the geometry before and
  // after; the candidate slots hold every pair growth can bring into contact until the next
  // rebuild) and the kinetic and potential energy the added mass carries.
  if (max_travel_ + (factor - 1.0) * *std::max_element(spheres_.radius.begin(), spheres_.radius.end()) >= margin_) {
    rebuild();
  }
  const auto& law = detail::kernels_of(params_.contact_law);
  const detail::ForceInput in = force_input();
  const Real before = law.normal_energy_now(in, pairs_, wall_slots_);
  const Real f3 = factor * factor * factor;
  Real translational = 0.0, rotational = 0.0;
  for (std::size_t i = 0; i < spheres_.n(); ++i) {
    translational += 0.5 * spheres_.mass[i] * spheres_.velocity[i].squaredNorm();
    rotational += 0.5 * spheres_.inertia[i] * spheres_.angular_velocity[i].squaredNorm();
    spheres_.radius[i] *= factor;
    spheres_.mass[i] *= f3;
    spheres_.inertia[i] *= f3 * factor * factor;
  }
  min_radius_ *= factor;  // every radius scales: the smallest stays the smallest
  const Real after = law.normal_energy_now(in, pairs_, wall_slots_);
  // The added mass also carries gravity potential (-m g.x, m x factor^3).
  const Real potential_before = potential_energy() / f3;
  work_in_ += (after - before) + (f3 - 1.0) * (translational + potential_before) +
              (f3 * factor * factor - 1.0) * rotational;
  Real travel = 0.0;
  for (std::size_t i = 0; i < spheres_.n(); ++i)
    travel = std::max(travel, (spheres_.position[i] - reference_position_[i]).norm() + (spheres_.radius[i] - reference_radius_[i]));
  max_travel_ = std::max(max_travel_, travel);
  if (max_travel_ >= margin_) needs_rebuild_ = true;
}

detail::ForceInput DemEngine::force_input() const {
  return {spheres_.position, spheres_.velocity, spheres_.angular_velocity, spheres_.radius,
          material_.young_modulus, material_.stiffness_ratio, std::tan(material_.friction_angle),
          std::tan(wall_params_.friction_angle), dt_, &walls_.box, &walls_.velocity, threads_};
}

}  // namespace p2f::dem
