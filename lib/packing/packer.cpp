#include "packing/packer.hpp"

#include "core/timer.hpp"
#include "dem/engine.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <optional>

namespace p2f::packing {
namespace {

/// Steps between two engine snapshots kept during growth, to go back to after a crush.
constexpr std::int64_t growth_snapshot_interval = 200;
/// Halvings of the growth rate tried before a crush during growth stops the packing.
constexpr int max_growth_backoffs = 4;

enum Stage { growth = 0, lubrication = 1, relaxation = 2 };
const char* stage_name(Stage s) {
  return s == growth ? "growth" : (s == lubrication ? "lubrication" : "relaxation");
}

Real mean_wall_stress(const dem::WallState& w) {
  Real s = 0.0;
  for (int k = 0; k < n_walls; ++k) s += w.stress(k);
  return s / n_walls;
}

void record(PackHistory& h, const dem::DemMeasures& m, Stage stage, Real friction, Real growth_factor) {
  h["step"].push_back(static_cast<double>(m.step));
  h["time"].push_back(m.time);
  h["stage"].push_back(stage);
  h["porosity"].push_back(m.porosity);
  h["friction"].push_back(friction);
  h["mean_stress"].push_back(m.mean_stress);
  h["unbalanced_force"].push_back(m.unbalanced_force);
  h["coordination"].push_back(m.coordination);
  h["growth_factor"].push_back(growth_factor);
}

/// Drops the history rows recorded after `step`.
void truncate_history(PackHistory& h, std::int64_t step) {
  const std::vector<double>& steps = h["step"];
  const auto keep = static_cast<std::size_t>(
      std::upper_bound(steps.begin(), steps.end(), static_cast<double>(step)) - steps.begin());
  for (auto& [name, column] : h) column.resize(std::min(keep, column.size()));
}

/// The state growth goes back to after a crushed sphere: the engine and the packer's own
/// variables at a step of the growth stage.
struct GrowthSnapshot {
  dem::EngineState engine;
  Real growth_factor;
  bool goal_reached;
};

/// A settled state of the lubrication stage and its friction, kept for going back to when the
/// next friction step overshoots the target porosity.
struct FrictionPoint {
  dem::EngineState engine;
  Real mu;
  Real growth_factor;
};

/// Halvings of the friction interval after an overshoot (8: 1/256 of the last geometric step).
constexpr int max_friction_halvings = 8;

/// The packing at the PSD's own scale: every length divided by the growth factor.
particles::Packing rescaled(const dem::DemEngine& e, const particles::Packing& cloud, Real growth_factor) {
  particles::Packing p;
  p.psd = cloud.psd;
  const Real s = 1.0 / growth_factor;
  const Box& box = e.walls().box;
  p.box = Box{box.lo, box.lo + s * box.size()};
  const particles::ParticleSet& sp = e.particles();
  for (std::size_t i = 0; i < sp.n(); ++i)
    p.spheres.add(box.lo + s * (sp.position[i] - box.lo), s * sp.radius[i], 0.0, sp.id[i]);
  return p;
}

}  // namespace

void PackParams::validate() const {
  auto v = [](Real x) { return fmt::format("{}", x); };
  if (!(target_porosity > 0.0 && target_porosity < 1.0))
    throw input_error({}, "pack.target_porosity", v(target_porosity), "must be in (0, 1)");
  if (!(porosity_tolerance > 0.0 && porosity_tolerance < 0.1))
    throw input_error({}, "pack.porosity_tolerance", v(porosity_tolerance), "must be in (0, 0.1)");
  if (!(target_stress > 0.0 && std::isfinite(target_stress)))
    throw input_error({}, "pack.target_stress", v(target_stress), "must be finite and > 0");
  if (!(friction_factor > 0.0 && friction_factor < 1.0))
    throw input_error({}, "pack.friction_factor", v(friction_factor), "must be in (0, 1)");
  if (lubrication_interval < 1)
    throw input_error({}, "pack.lubrication_interval", fmt::format("{}", lubrication_interval), "must be >= 1");
  if (growth_interval < 1)
    throw input_error({}, "pack.growth_interval", fmt::format("{}", growth_interval), "must be >= 1");
  if (!(max_unbalanced_force > 0.0 && max_unbalanced_force < 1.0))
    throw input_error({}, "pack.max_unbalanced_force", v(max_unbalanced_force), "must be in (0, 1)");
  if (history_interval < 1)
    throw input_error({}, "pack.history_interval", fmt::format("{}", history_interval), "must be >= 1");
  if (max_steps < 1) throw input_error({}, "pack.max_steps", fmt::format("{}", max_steps), "must be >= 1");
}

PackResult pack(const particles::Packing& cloud, const particles::Material& material,
                const dem::DemParams& dem_params, const PackParams& params, Progress* progress) {
  params.validate();
  Stopwatch clock;
  dem::DemEngine e(cloud.spheres, cloud.box, material, dem_params);
  PackResult result;
  const Real goal = params.target_stress;
  Real fast_rate = 2.0 * goal / material.young_modulus;  // halved by each back-off
  std::deque<GrowthSnapshot> saved;  // the last two, growth_snapshot_interval steps apart
  const Real start_porosity = dem::measure(e).porosity;
  Real mu = std::tan(material.friction_angle);
  Real growth_factor = 1.0;
  bool goal_reached = false;
  bool friction_exhausted = false;
  // The last settled lubrication state above the porosity band, the friction that compacted
  // below it (-1: none yet) and the halvings of the friction interval between the two so far
  // (going back, and stepping on from above; result.friction_bisections counts the former).
  std::optional<FrictionPoint> above;
  Real mu_below = -1.0;
  int halvings = 0;
  Real last_porosity = 1.0;  // at the last settled lubrication check
  Stage stage = growth;
  std::int64_t stage_start = 0;
  dem::DemMeasures m = dem::measure(e);
  record(result.history, m, stage, mu, growth_factor);
  while (true) {
    if (e.step_count() >= params.max_steps) {
      result.status = {StatusCode::not_converged,
                       fmt::format("pack: no stable packing after pack.max_steps = {} steps ({} stage, porosity "
                                   "{:.4f}, friction {:.4g}, mean stress {:.4g} Pa, unbalanced force {:.3g})",
                                   params.max_steps, stage_name(stage), m.porosity, mu, m.mean_stress, m.unbalanced_force)};
      break;
    }
    if (stage == growth && e.step_count() % growth_snapshot_interval == 0) {
      saved.push_back({e.snapshot(), growth_factor, goal_reached});
      if (saved.size() > 2) saved.pop_front();
    }
    if (e.step_count() % params.growth_interval == 0) {
      // The growth law (docs/MODEL.md section 2), applied once per growth interval.
      const Real sigma = mean_wall_stress(e.walls());
      // m_max - 1 per application, as MODEL.md states it (2e4 / E early at 10 kPa): a faster
      // law lets coarse spheres grow into fines faster than the fines can move away.
      const Real rate = goal_reached ? 0.1 * fast_rate : fast_rate;
      const Real factor = 1.0 + std::clamp((goal - sigma) / goal, -1.0, 1.0) * rate;
      e.scale_radii(factor);
      growth_factor *= factor;
    }
    const Status s = e.step();
    if (!s.ok() && stage == growth && result.growth_backoffs < max_growth_backoffs && !saved.empty()) {
      // A sphere crushed between growing neighbours (a fine one between coarse ones, which the
      // mean stress does not see): go back to a snapshot taken before it started and grow at
      // half the rate from there. A packing that never fails is not changed by this.
      const std::int64_t failed_at = e.step_count();
      const std::size_t back = saved.back().engine.stepping.step_count + growth_snapshot_interval / 2 <= failed_at ? saved.size() - 1 : 0;
      GrowthSnapshot& g = saved[back];
      spdlog::warn("pack: {}; growth goes back to step {} at half the rate", s.message, g.engine.stepping.step_count);
      e = dem::DemEngine::restore(g.engine);
      growth_factor = g.growth_factor;
      goal_reached = g.goal_reached;
      saved.resize(back + 1);
      truncate_history(result.history, e.step_count());
      fast_rate *= 0.5;
      ++result.growth_backoffs;
      m = dem::measure(e);
      continue;
    }
    if (!s.ok()) {
      const std::string backoffs =
          result.growth_backoffs == 0
              ? std::string()
              : fmt::format(" (after {} back-offs of the growth, which ran at {:g} x its rate; lower "
                            "pack.target_stress or raise material.young_modulus)",
                            result.growth_backoffs, result.growth_rate_scale());
      result.status = {s.code, fmt::format("pack: {} stage: {}{}", stage_name(stage), s.message, backoffs)};
      m = dem::measure(e);
      break;
    }
    const std::int64_t step = e.step_count();
    const bool at_history = step % params.history_interval == 0;
    const bool at_lubrication = stage == lubrication && step - stage_start >= params.lubrication_interval &&
                                (step - stage_start) % 50 == 0;
    if (!at_history && !at_lubrication && step % 50 != 0) continue;
    m = dem::measure(e);
    if (at_history) record(result.history, m, stage, mu, growth_factor);
    const Real stress_error = std::abs(m.mean_stress - goal) / goal;
    if (!goal_reached && stress_error < 0.05) goal_reached = true;
    if (progress) {
      const Real done = (start_porosity - m.porosity) / std::max(start_porosity - params.target_porosity, 1e-6);
      progress->update(static_cast<std::int64_t>(1000.0 * std::clamp(done, 0.0, 1.0)));
    }
    if (stage == growth && goal_reached && stress_error < 0.05 && m.unbalanced_force < params.max_unbalanced_force) {
      spdlog::info("pack: growth done at step {}: porosity {:.4f}, Z {:.2f}, growth factor {:.4f}", step, m.porosity,
                   m.coordination, growth_factor);
      stage = m.porosity <= params.target_porosity + 0.5 * params.porosity_tolerance ? relaxation : lubrication;
      result.friction_angle = material.friction_angle;
      stage_start = step;
    } else if (at_lubrication) {
      // The porosity is judged on a packing near equilibrium (the friction step waits, up to
      // four intervals, for the unbalanced force to come down), so that relaxing afterwards
      // changes it little.
      const bool settled = m.unbalanced_force < 2.0 * params.max_unbalanced_force ||
                           step - stage_start >= 4 * params.lubrication_interval;
      if (!settled) continue;
      stage_start = step;
      const Real band_top = params.target_porosity + 0.5 * params.porosity_tolerance;
      // Accepted: [target, target + tolerance / 2]; the relaxation then compacts by ~1e-3 at most.
      const Real band_bottom = params.target_porosity;
      const bool overshot = m.porosity < band_bottom && above && halvings < max_friction_halvings;
      if (m.porosity <= band_top && !overshot) {
        // The material's friction comes back for the relaxation: it locks the structure (the
        // porosity then hardly moves) and is the friction the sample has in later stages.
        stage = relaxation;
        result.friction_angle = std::atan(mu);
        spdlog::info("pack: porosity {:.4f} reached at step {} with friction {:.4g}; relaxing", m.porosity, step, mu);
        mu = std::tan(material.friction_angle);
      } else if (overshot) {
        // The last friction step compacted past the band (at low friction the porosity falls
        // steeply with it): back to the last packing above the band, and bisect the friction
        // between that one's and this one's.
        spdlog::info("pack: porosity {:.4f} at step {} with friction {:.4g} is below the target {}; back to step {} "
                     "(friction {:.4g})",
                     m.porosity, step, mu, params.target_porosity, above->engine.stepping.step_count, above->mu);
        mu_below = mu;
        e = dem::DemEngine::restore(above->engine);
        growth_factor = above->growth_factor;
        truncate_history(result.history, e.step_count());
        stage_start = e.step_count();
        friction_exhausted = false;
        ++halvings;
        ++result.friction_bisections;
        mu = 0.5 * (above->mu + mu_below);
        m = dem::measure(e);
      } else if (friction_exhausted) {
        // Frictionless and above the band: wait while it still compacts (it may yet pass the
        // band, and a bisection then goes back to the last packing with friction); once it
        // stops, the result says the target is unreachable.
        if (last_porosity - m.porosity < 0.25 * params.porosity_tolerance) stage = relaxation;
      } else {
        // Above the band: this packing is where a bisection would come back to.
        above = FrictionPoint{e.snapshot(), mu, growth_factor};
        if (mu_below >= 0.0) {
          ++halvings;
          mu = 0.5 * (mu + mu_below);
        } else if (mu < 1e-2) {
          mu = 0.0;
          result.friction_angle = 0.0;
          friction_exhausted = true;
        } else {
          mu *= params.friction_factor;
        }
      }
      e.set_friction_angle(std::atan(mu));
      last_porosity = m.porosity;
    } else if (stage == relaxation && stress_error < 0.01 && m.unbalanced_force < params.max_unbalanced_force) {
      break;
    }
  }
  // The final state, unless the loop has just recorded this very step (a stop on a history
  // step would otherwise give two rows of the same step).
  const std::vector<double>& recorded = result.history["step"];
  if (recorded.empty() || recorded.back() != static_cast<double>(m.step)) record(result.history, m, stage, mu, growth_factor);
  result.final_measures = m;
  result.growth_factor = growth_factor;
  result.steps = e.step_count();
  result.rebuilds = e.n_rebuilds();
  result.packing = rescaled(e, cloud, growth_factor);
  result.packing.target_porosity = params.target_porosity;
  if (result.status.ok() && friction_exhausted && m.porosity > params.target_porosity + params.porosity_tolerance) {
    result.status = {StatusCode::not_converged,
                     fmt::format("pack: the target porosity {} is unreachable for this size distribution: "
                                 "frictionless, the packing stops at {:.4f} (stable, mean stress {:.4g} Pa)",
                                 params.target_porosity, m.porosity, m.mean_stress)};
  }
  result.wall_seconds = clock.seconds();
  return result;
}

}  // namespace p2f::packing
