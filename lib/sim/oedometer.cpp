#include "sim/oedometer.hpp"

#include "dem/measures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace p2f::sim {

Status settle(dem::DemEngine& engine, const SettleParams& params, std::int64_t* steps, const StepHook& hook,
              std::int64_t start_step) {
  const std::int64_t start = start_step >= 0 ? start_step : engine.step_count();
  const std::int64_t resumed = engine.step_count() - start;
  auto done = [&] {
    const dem::DemMeasures m = dem::measure(engine);
    if (!(m.unbalanced_force < params.max_unbalanced_force)) return false;
    for (int w = 0; w < n_walls; ++w) {
      const dem::WallControl& c = engine.wall_params().faces[static_cast<std::size_t>(w)];
      if (c.mode != dem::WallMode::stress) continue;
      if (std::abs(m.wall_stress[static_cast<std::size_t>(w)] - c.target_stress) > params.stress_tolerance * c.target_stress)
        return false;
    }
    return true;
  };
  Status s;
  std::int64_t previous = resumed;
  while (!done()) {
    const std::int64_t n = engine.step_count() - start;
    if (hook.interval > 0 && hook.call && n > resumed && n / hook.interval != previous / hook.interval) hook.call(n);
    previous = n;
    if (n >= params.max_steps) {
      s = Status::failure(StatusCode::not_converged,
                          fmt::format("settle: no equilibrium after {} steps", params.max_steps));
      break;
    }
    s = engine.run(params.check_interval);
    if (!s.ok()) break;
  }
  if (steps) *steps = engine.step_count() - start;
  return s;
}

ConsolidationRecord start_consolidation(const dem::DemEngine& engine, const ConsolidationParams& params) {
  if (!(params.duration > 0) || params.record_interval < 1 || params.n_layers < 1)
    throw RunError("consolidate: duration > 0, record_interval >= 1 and n_layers >= 1 are required");
  ConsolidationRecord r;
  r.height = engine.walls().box.size().z();
  r.start_time = engine.time();
  r.start_top = engine.walls().box.hi.z();
  for (int l = 0; l < params.n_layers; ++l) r.layer_height.push_back((l + 0.5) * r.height / params.n_layers);
  return r;
}

void continue_consolidation(dem::DemEngine& engine, CoupledFlow& flow, const ConsolidationParams& params,
                            ConsolidationRecord& r, const StepHook& hook) {
  if (r.layer_height.size() != static_cast<std::size_t>(params.n_layers))
    throw RunError(fmt::format("consolidate: the record has {} layers, the parameters {}", r.layer_height.size(),
                               params.n_layers));
  auto record = [&] {
    r.time.push_back(engine.time() - r.start_time);
    r.settlement.push_back(r.start_top - engine.walls().box.hi.z());
    r.top_stress.push_back(engine.walls().stress(z_max));
    r.bottom_stress.push_back(engine.walls().stress(z_min));
    std::vector<Real> sum(static_cast<std::size_t>(params.n_layers), 0.0), weight(sum.size(), 0.0);
    const pfv::PoreGeometry& g = flow.geometry();
    const Real height = engine.walls().box.size().z();
    for (std::size_t k = 0; k < g.volume.size(); ++k) {
      const Real zeta = (g.power_centre[k].z() - engine.walls().box.lo.z()) / height;
      const int l = std::clamp(static_cast<int>(zeta * params.n_layers), 0, params.n_layers - 1);
      sum[static_cast<std::size_t>(l)] += g.volume[k] * flow.solution().cell_pressure[k];
      weight[static_cast<std::size_t>(l)] += g.volume[k];
    }
    for (std::size_t l = 0; l < sum.size(); ++l) sum[l] = weight[l] > 0 ? sum[l] / weight[l] : 0.0;
    r.layer_pressure.push_back(std::move(sum));
  };
  const std::int64_t resumed = r.steps;
  while (engine.time() - r.start_time < params.duration) {
    if (hook.due(r.steps, resumed)) hook.call(r.steps);
    flow.before_step(engine);
    if (r.steps % params.record_interval == 0) record();
    r.status = engine.step();
    ++r.steps;
    if (!r.status.ok()) break;
  }
  flow.final_update(engine);
  record();
  r.worst_mass_balance = flow.worst_mass_balance();
}

ConsolidationRecord consolidate(dem::DemEngine& engine, CoupledFlow& flow, const ConsolidationParams& params) {
  ConsolidationRecord r = start_consolidation(engine, params);
  continue_consolidation(engine, flow, params, r);
  return r;
}

TerzaghiErrors compare_with_terzaghi(const ConsolidationRecord& r, const Terzaghi& terzaghi, Real final_settlement,
                                     Real min_time_factor) {
  TerzaghiErrors e;
  for (std::size_t i = 0; i < r.time.size(); ++i) {
    const Real U = terzaghi.degree(r.time[i]);
    e.settlement = std::max(e.settlement, std::abs(r.settlement[i] - U * final_settlement) / final_settlement);
    if (terzaghi.time_factor(r.time[i]) < min_time_factor) continue;
    for (std::size_t l = 0; l < r.layer_height.size(); ++l)
      e.pressure = std::max(e.pressure,
                            std::abs(r.layer_pressure[i][l] - terzaghi.pressure(r.layer_height[l], r.time[i])) / terzaghi.load);
  }
  return e;
}

}  // namespace p2f::sim
