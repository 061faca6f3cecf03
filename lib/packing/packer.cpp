#include "packing/packer.hpp"

#include "core/timer.hpp"
#include "dem/engine.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <numbers>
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

/// The mean stress that growth is driven by: the walls' in a walled box; with a periodic axis,
/// the Love-Weber mean stress (1/3V) sum_c f_c . l_c of every contact (a periodic axis has no
/// wall to measure).
Real growth_stress(const dem::DemEngine& e) {
  if (!e.cell().any()) return mean_wall_stress(e.walls());
  const auto& sp = e.particles();
  const auto& c = e.contacts();
  Real sum = 0.0;
  for (std::size_t s = 0; s < c.size(); ++s) {
    if (c.overlap[s] <= 0.0) continue;
    const auto i = static_cast<std::size_t>(c.first[s]), j = static_cast<std::size_t>(c.second[s]);
    sum += c.force[s].dot(e.cell().minimum_image(sp.position[j] - sp.position[i]));
  }
  const auto& wc = e.wall_contacts();
  for (std::size_t s = 0; s < wc.size(); ++s)
    if (wc.overlap[s] > 0.0)
      sum += -wall_sign(wc.wall[s]) * wc.force[s][wall_axis(wc.wall[s])] *
             (sp.radius[static_cast<std::size_t>(wc.particle[s])] - 0.5 * wc.overlap[s]);
  return sum / (3.0 * e.walls().box.volume());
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
  Real porosity;
};

/// Halvings of the friction interval after an overshoot (8: 1/256 of the last geometric step).
constexpr int max_friction_halvings = 8;
/// Lubrication intervals a packing in the porosity band is waited for to reach equilibrium.
constexpr std::int64_t max_band_wait = 20;

/// The friction of the second growth, when growth at the material's friction ends denser than
/// the target: 60 deg (tan = 1.73). Without rolling resistance more friction hardly loosens a
/// grown packing further: on the paper's mixture (3000 spheres, M = 0.3, 10 kPa) growth at
/// 40-85 deg ends at porosity 0.361-0.368 with no trend, against 0.347 at 30 deg.
constexpr Real loose_growth_friction_angle = std::numbers::pi / 3.0;

/// The packing at the PSD's own scale: every length divided by the growth factor.
particles::Packing rescaled(const dem::DemEngine& e, const particles::Packing& cloud, Real growth_factor) {
  particles::Packing p;
  p.psd = cloud.psd;
  p.periodic = cloud.periodic;
  const Real s = 1.0 / growth_factor;
  const Box& box = e.walls().box;
  p.box = Box{box.lo, box.lo + s * box.size()};
  const particles::ParticleSet& sp = e.particles();
  for (std::size_t i = 0; i < sp.n(); ++i)
    p.spheres.add(box.lo + s * (sp.position[i] - box.lo), s * sp.radius[i], 0.0, sp.id[i]);
  p.image = e.cell().image_counters();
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

namespace {

/// The packer as a small state machine: growth (radii scaled every growth interval until the
/// mean wall stress holds the target), lubrication (the friction lowered step by step, bisected
/// after an overshoot, until the porosity is in the band), relaxation (the material's friction
/// back, until equilibrium). One object per pack() call.
class Packer {
 public:
  Packer(const particles::Packing& cloud, const particles::Material& material, const dem::DemParams& dem_params,
         const PackParams& params, Progress* progress)
      : cloud_(cloud), material_(material), dem_params_(dem_params), params_(params), progress_(progress),
        e_(cloud.spheres, cloud.box, material, dem_params, {}, cloud.periodic), goal_(params.target_stress),
        fast_rate_(2.0 * goal_ / material.young_modulus), mu_(std::tan(material.friction_angle)) {
    start_porosity_ = dem::measure(e_).porosity;
    m_ = dem::measure(e_);
    record(result_.history, m_, stage_, mu_, growth_factor_);
  }

  PackResult run() {
    while (step_once()) {
    }
    return finish();
  }

 private:
  /// One engine step with what goes around it; false when the packing is done or failed.
  bool step_once() {
    if (e_.step_count() >= params_.max_steps) {
      result_.status = {StatusCode::not_converged,
                        fmt::format("pack: no stable packing after pack.max_steps = {} steps ({} stage, porosity "
                                    "{:.4f}, friction {:.4g}, mean stress {:.4g} Pa, unbalanced force {:.3g})",
                                    params_.max_steps, stage_name(stage_), m_.porosity, mu_, m_.mean_stress,
                                    m_.unbalanced_force)};
      return false;
    }
    grow();
    const Status s = e_.step();
    if (!s.ok()) return back_off(s);
    const std::int64_t step = e_.step_count();
    const bool at_history = step % params_.history_interval == 0;
    const bool at_lubrication = stage_ == lubrication && step - stage_start_ >= params_.lubrication_interval &&
                                (step - stage_start_) % 50 == 0;
    if (!at_history && !at_lubrication && step % 50 != 0) return true;
    m_ = dem::measure(e_);
    if (at_history) record(result_.history, m_, stage_, mu_, growth_factor_);
    const Real stress_error = std::abs(m_.mean_stress - goal_) / goal_;
    if (!goal_reached_ && stress_error < 0.05) goal_reached_ = true;
    if (progress_) {
      const Real done = (start_porosity_ - m_.porosity) / std::max(start_porosity_ - params_.target_porosity, 1e-6);
      progress_->update(static_cast<std::int64_t>(1000.0 * std::clamp(done, 0.0, 1.0)));
    }
    if (stage_ == growth && goal_reached_ && stress_error < 0.05 && m_.unbalanced_force < params_.max_unbalanced_force) {
      return end_growth(step);
    } else if (at_lubrication) {
      lubricate(step);
    } else if (stage_ == relaxation && stress_error < 0.01 && m_.unbalanced_force < params_.max_unbalanced_force) {
      if (relaxing_from_growth_ && m_.porosity < params_.target_porosity - params_.porosity_tolerance)
        return dense_growth();
      return false;
    }
    return true;
  }

  /// Growth stage: a snapshot every growth_snapshot_interval steps; every stage: the growth law
  /// (docs/model.md section 2) once per growth interval.
  void grow() {
    if (stage_ == growth && e_.step_count() % growth_snapshot_interval == 0) {
      saved_.push_back({e_.snapshot(), growth_factor_, goal_reached_});
      if (saved_.size() > 2) saved_.pop_front();
    }
    if (e_.step_count() % params_.growth_interval != 0) return;
    const Real sigma = growth_stress(e_);
    // m_max - 1 per application, as docs/model.md section 2 states it (2e4 / E early at
    // 10 kPa): a faster law lets coarse spheres grow into fines faster than the fines can move
    // away.
    const Real rate = goal_reached_ ? 0.1 * fast_rate_ : fast_rate_;
    const Real factor = 1.0 + std::clamp((goal_ - sigma) / goal_, -1.0, 1.0) * rate;
    e_.scale_radii(factor);
    growth_factor_ *= factor;
  }

  /// A failed step: in growth, back to a snapshot at half the rate (true: go on); else the
  /// packing fails (false).
  bool back_off(const Status& s) {
    if (stage_ == growth && result_.growth_backoffs < max_growth_backoffs && !saved_.empty()) {
      // A sphere crushed between growing neighbours (a fine one between coarse ones, which the
      // mean stress does not see): go back to a snapshot taken before it started and grow at
      // half the rate from there. A packing that never fails is not changed by this.
      const std::int64_t failed_at = e_.step_count();
      const std::size_t back =
          saved_.back().engine.stepping.step_count + growth_snapshot_interval / 2 <= failed_at ? saved_.size() - 1 : 0;
      GrowthSnapshot& g = saved_[back];
      spdlog::warn("pack: {}; growth goes back to step {} at half the rate", s.message, g.engine.stepping.step_count);
      go_back_to(g.engine);
      growth_factor_ = g.growth_factor;
      goal_reached_ = g.goal_reached;
      saved_.resize(back + 1);
      truncate_history(result_.history, e_.step_count());
      fast_rate_ *= 0.5;
      ++result_.growth_backoffs;
      m_ = dem::measure(e_);
      return true;
    }
    const std::string backoffs =
        result_.growth_backoffs == 0
            ? std::string()
            : fmt::format(" (after {} back-offs of the growth, which ran at {:g} x its rate; lower "
                          "pack.target_stress or raise material.young_modulus)",
                          result_.growth_backoffs, result_.growth_rate_scale());
    result_.status = {s.code, fmt::format("pack: {} stage: {}{}", stage_name(stage_), s.message, backoffs)};
    m_ = dem::measure(e_);
    return false;
  }

  /// The end of growth: relaxation when the porosity is in the band, lubrication above it;
  /// below it (growth alone compacted past the target), growth again from the cloud at a high
  /// friction, and when that too ends below the band the target is refused with the loosest
  /// porosity reached (false: the packing stops).
  bool end_growth(std::int64_t step) {
    const Real mu_deg = std::atan(mu_) * 180.0 / std::numbers::pi;
    spdlog::info("pack: growth done at step {}: porosity {:.4f}, Z {:.2f}, growth factor {:.4f}, friction {:.4g} deg",
                 step, m_.porosity, m_.coordination, growth_factor_, mu_deg);
    result_.friction_angle = std::atan(mu_);
    result_.growth_friction_angle = std::atan(mu_);
    stage_start_ = step;
    const Real band_top = params_.target_porosity + 0.5 * params_.porosity_tolerance;
    const Real band_bottom = params_.target_porosity - 0.5 * params_.porosity_tolerance;
    if (m_.porosity < band_bottom) return dense_growth();
    stage_ = m_.porosity <= band_top ? relaxation : lubrication;
    // The grown packing is the first one a friction step that compacts past the band goes back
    // to. One in the band relaxes at once; as the relaxation brings the stress from within 5 %
    // to within 1 % of the goal, growth goes on and may compact it past the band (0.3494 to
    // 0.3453 on 10 000 spheres of the paper's mixture at 60 deg): it is judged again after.
    if (stage_ == lubrication) above_ = FrictionPoint{e_.snapshot(), mu_, growth_factor_, m_.porosity};
    relaxing_from_growth_ = stage_ == relaxation;
    return true;
  }

  /// Growth compacted below the target: growth again at a high friction, or, after that one,
  /// the target refused (false: the packing stops).
  bool dense_growth() {
    const Real mu_deg = std::atan(mu_) * 180.0 / std::numbers::pi;
    growth_ends_.push_back({mu_deg, m_.porosity});
    if (!first_growth_ && std::atan(mu_) < loose_growth_friction_angle) {
      first_growth_ = FrictionPoint{e_.snapshot(), mu_, growth_factor_, m_.porosity};
      first_growth_measures_ = m_;
      first_growth_history_ = result_.history;
      regrow();
      return true;
    }
    // Refused: the packing kept is the loosest of the growths (a grown packing at a high
    // friction is not always looser: the outcome scatters by a few 1e-3).
    if (first_growth_ && first_growth_measures_.porosity > m_.porosity) {
      // The second growth is undone; the first, counted as undone when it was left, is kept.
      go_back_to(first_growth_->engine);
      mu_ = first_growth_->mu;
      growth_factor_ = first_growth_->growth_factor;
      m_ = first_growth_measures_;
      result_.friction_angle = result_.growth_friction_angle = std::atan(mu_);
      result_.history = first_growth_history_;
    }
    std::string tried;
    for (const auto& [deg, n] : growth_ends_)
      tried += fmt::format("{}{:.4f} at {:.4g} deg", tried.empty() ? "" : " and ", n, deg);
    result_.status = {StatusCode::not_converged,
                      fmt::format("pack: the target porosity {} is looser than growth reaches for this size "
                                  "distribution at pack.target_stress = {:.4g} Pa: growth stops at porosity {} "
                                  "friction; the packing kept is the loosest, {:.4f} (stable, mean stress "
                                  "{:.4g} Pa): ask for pack.target_porosity <= {:.3f}",
                                  params_.target_porosity, goal_, tried, m_.porosity, m_.mean_stress,
                                  std::floor(1000.0 * m_.porosity) / 1000.0)};
    return false;
  }

  /// Growth again from the cloud, at loose_growth_friction_angle: the first growth, at the
  /// material's friction, compacted below the target. The history restarts with the cloud; the
  /// growth rate keeps its back-offs.
  void regrow() {
    spdlog::info("pack: growth at friction {:.4g} deg compacted to {:.4f}, below the target {}; growing again "
                 "from the cloud at {:.4g} deg",
                 std::atan(mu_) * 180.0 / std::numbers::pi, m_.porosity, params_.target_porosity,
                 loose_growth_friction_angle * 180.0 / std::numbers::pi);
    result_.first_growth_porosity = m_.porosity;
    result_.steps_discarded += e_.step_count();
    // The time step is re-estimated every step, not every dem.check_interval steps: at 60 deg
    // the tangential springs rarely slide, and a fine sphere's first contact between two
    // estimates found the step at 2.3-3.5 x its critical value (400 spheres of the paper's
    // mixture: unstable four times, at any growth rate).
    dem::DemParams every_step = dem_params_;
    every_step.check_interval = 1;
    e_ = dem::DemEngine(cloud_.spheres, cloud_.box, material_, every_step, {}, cloud_.periodic);
    mu_ = std::tan(loose_growth_friction_angle);
    e_.set_friction_angle(loose_growth_friction_angle);
    growth_factor_ = 1.0;
    goal_reached_ = false;
    relaxing_from_growth_ = false;
    saved_.clear();
    stage_ = growth;
    stage_start_ = 0;
    truncate_history(result_.history, 0);
    m_ = dem::measure(e_);
  }

  /// A lubrication check: the next friction, a bisection back after an overshoot, or the end.
  void lubricate(std::int64_t step) {
    // The porosity is judged on a packing near equilibrium (the friction step waits, up to
    // four intervals, for the unbalanced force to come down), so that relaxing afterwards
    // changes it little.
    const bool settled = m_.unbalanced_force < 2.0 * params_.max_unbalanced_force ||
                         step - stage_start_ >= 4 * params_.lubrication_interval;
    if (!settled) return;
    const Real band_top = params_.target_porosity + 0.5 * params_.porosity_tolerance;
    // Accepted: [target, target + tolerance / 2], on a packing at equilibrium: one still
    // moving (the unbalanced force above max_unbalanced_force) may be collapsing through the
    // band, and the relaxation would carry it on past the target (by 3e-3 on the paper's
    // mixture, 3000 spheres, target 0.34). It is waited for, up to max_band_wait intervals.
    const Real band_bottom = params_.target_porosity;
    const bool in_band = m_.porosity >= band_bottom && m_.porosity <= band_top;
    if (in_band && m_.unbalanced_force >= params_.max_unbalanced_force &&
        step - stage_start_ < max_band_wait * params_.lubrication_interval)
      return;
    stage_start_ = step;
    const bool overshot = m_.porosity < band_bottom && above_ && halvings_ < max_friction_halvings;
    if (m_.porosity <= band_top && !overshot) {
      // The material's friction comes back for the relaxation: it locks the structure (the
      // porosity then hardly moves) and is the friction the sample has in later stages.
      stage_ = relaxation;
      result_.friction_angle = std::atan(mu_);
      spdlog::info("pack: porosity {:.4f} reached at step {} with friction {:.4g}; relaxing", m_.porosity, step, mu_);
      // After a growth at a friction above the material's, the higher one stays: the lower
      // would compact the packing past the target.
      mu_ = std::max(mu_, std::tan(material_.friction_angle));
    } else if (overshot) {
      bisect_back(step);
    } else if (friction_exhausted_) {
      // Frictionless and above the band: wait while it still compacts (it may yet pass the
      // band, and a bisection then goes back to the last packing with friction); once it
      // stops, the result says the target is unreachable.
      if (last_porosity_ - m_.porosity < 0.25 * params_.porosity_tolerance) stage_ = relaxation;
    } else {
      // Above the band and at equilibrium: this packing is where a bisection would come back
      // to (one still moving may be collapsing, and would carry every friction past the band).
      if (m_.unbalanced_force < params_.max_unbalanced_force) above_ = FrictionPoint{e_.snapshot(), mu_, growth_factor_, m_.porosity};
      if (mu_below_ >= 0.0) {
        ++halvings_;
        mu_ = 0.5 * (mu_ + mu_below_);
      } else if (mu_ < 1e-2) {
        mu_ = 0.0;
        result_.friction_angle = 0.0;
        friction_exhausted_ = true;
      } else {
        mu_ *= params_.friction_factor;
      }
    }
    e_.set_friction_angle(std::atan(mu_));
    last_porosity_ = m_.porosity;
  }

  /// Every return to an earlier state: the steps since it count as undone (result.steps_discarded).
  void go_back_to(const dem::EngineState& earlier) {
    result_.steps_discarded += e_.step_count() - earlier.stepping.step_count;
    e_ = dem::DemEngine::restore(earlier);
  }

  /// The last friction step compacted past the band (at low friction the porosity falls
  /// steeply with it): back to the last packing above the band, and bisect the friction
  /// between that one's and this one's.
  void bisect_back(std::int64_t step) {
    spdlog::info("pack: porosity {:.4f} at step {} with friction {:.4g} is below the target {}; back to step {} "
                 "(friction {:.4g})",
                 m_.porosity, step, mu_, params_.target_porosity, above_->engine.stepping.step_count, above_->mu);
    mu_below_ = mu_;
    below_porosity_ = m_.porosity;
    go_back_to(above_->engine);
    growth_factor_ = above_->growth_factor;
    truncate_history(result_.history, e_.step_count());
    stage_start_ = e_.step_count();
    friction_exhausted_ = false;
    ++halvings_;
    ++result_.friction_bisections;
    mu_ = 0.5 * (above_->mu + mu_below_);
    m_ = dem::measure(e_);
  }

  PackResult finish() {
    // The final state, unless the loop has just recorded this very step (a stop on a history
    // step would otherwise give two rows of the same step).
    const std::vector<double>& recorded = result_.history["step"];
    if (recorded.empty() || recorded.back() != static_cast<double>(m_.step))
      record(result_.history, m_, stage_, mu_, growth_factor_);
    result_.final_measures = m_;
    result_.growth_factor = growth_factor_;
    result_.steps = e_.step_count();
    result_.rebuilds = e_.n_rebuilds();
    result_.packing = rescaled(e_, cloud_, growth_factor_);
    result_.packing.target_porosity = params_.target_porosity;
    if (result_.status.ok() && friction_exhausted_ && m_.porosity > params_.target_porosity + params_.porosity_tolerance) {
      result_.status = {StatusCode::not_converged,
                        fmt::format("pack: the target porosity {} is unreachable for this size distribution: "
                                    "frictionless, the packing stops at {:.4f} (stable, mean stress {:.4g} Pa)",
                                    params_.target_porosity, m_.porosity, m_.mean_stress)};
    }
    const Real miss = m_.porosity - params_.target_porosity;
    if (result_.status.ok() && std::abs(miss) > params_.porosity_tolerance) {
      result_.status = {StatusCode::not_converged,
                        fmt::format("pack: the packing ends at porosity {:.4f}, {} the target {} by more than "
                                    "pack.porosity_tolerance = {} (friction at the end {:.4g} deg, {} friction "
                                    "bisections)",
                                    m_.porosity, miss > 0 ? "above" : "below", params_.target_porosity,
                                    params_.porosity_tolerance, std::atan(mu_) * 180.0 / std::numbers::pi,
                                    result_.friction_bisections)};
      if (above_ && below_porosity_ >= 0.0)
        result_.status.message += fmt::format(
            ": the porosity falls off a step as the friction goes down (the packing collapses), from {:.4f} at "
            "equilibrium with friction {:.4g} deg to {:.4f} with {:.4g} deg, and the target is inside the step: "
            "choose a pack.target_porosity outside it, or a wider pack.porosity_tolerance",
            above_->porosity, std::atan(above_->mu) * 180.0 / std::numbers::pi, below_porosity_,
            std::atan(mu_below_) * 180.0 / std::numbers::pi);
    }
    return std::move(result_);
  }

  const particles::Packing& cloud_;
  const particles::Material& material_;
  const dem::DemParams& dem_params_;
  const PackParams& params_;
  Progress* progress_;
  dem::DemEngine e_;
  PackResult result_;
  const Real goal_;
  Real fast_rate_;                     ///< Growth rate; halved by each back-off.
  std::deque<GrowthSnapshot> saved_;   ///< The last two, growth_snapshot_interval steps apart.
  Real start_porosity_ = 1.0;
  Real mu_;                            ///< Sphere-sphere friction coefficient now.
  Real growth_factor_ = 1.0;
  bool goal_reached_ = false;
  bool relaxing_from_growth_ = false;  ///< Relaxation straight after growth (no lubrication).
  bool friction_exhausted_ = false;
  // The last settled lubrication state above the porosity band, the friction that compacted
  // below it (-1: none yet) and the halvings of the friction interval between the two so far
  // (going back, and stepping on from above; result.friction_bisections counts the former).
  std::optional<FrictionPoint> above_;
  Real mu_below_ = -1.0;
  Real below_porosity_ = -1.0;  ///< Reached with mu_below_.
  int halvings_ = 0;
  Real last_porosity_ = 1.0;  ///< At the last settled lubrication check.
  // The end of the growth at the material's friction when it compacted below the target (the
  // packer then grew again at a higher friction), and every growth end below the band so far:
  // (friction [deg], porosity).
  std::optional<FrictionPoint> first_growth_;
  dem::DemMeasures first_growth_measures_;
  PackHistory first_growth_history_;
  std::vector<std::pair<Real, Real>> growth_ends_;
  Stage stage_ = growth;
  std::int64_t stage_start_ = 0;
  dem::DemMeasures m_;
};

}  // namespace

PackResult pack(const particles::Packing& cloud, const particles::Material& material,
                const dem::DemParams& dem_params, const PackParams& params, Progress* progress) {
  params.validate();
  Stopwatch clock;
  PackResult result = Packer(cloud, material, dem_params, params, progress).run();
  result.wall_seconds = clock.seconds();
  return result;
}

}  // namespace p2f::packing
