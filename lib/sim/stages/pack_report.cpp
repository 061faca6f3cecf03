#include "sim/stages/pack_report.hpp"

#include "particles/psd.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace p2f::sim::stage {

std::string packing_summary(const particles::Packing& p) {
  using namespace particles;
  const auto& s = p.spheres;
  const Vec3 size = p.box.size();
  std::string out;
  out += fmt::format("  {:<24} {}\n", "spheres", s.n());
  out += fmt::format("  {:<24} {:.6g} x {:.6g} x {:.6g} m\n", "box", size[0], size[1], size[2]);
  out += fmt::format("  {:<24} {:.6f}\n", "porosity", porosity(p));
  if (p.target_porosity >= 0) out += fmt::format("  {:<24} {:.6f}\n", "target porosity", p.target_porosity);
  if (!s.empty()) {
    const auto [rmin, rmax] = std::minmax_element(s.radius.begin(), s.radius.end());
    out += fmt::format("  {:<24} {:.6g} .. {:.6g} m\n", "diameter range", 2 * *rmin, 2 * *rmax);
    out += fmt::format("  {:<24} {:.6g} m\n", "d10 (by mass)", mass_quantile_diameter(s, 0.1));
    out += fmt::format("  {:<24} {:.6g} m\n", "d50 (by mass)", mass_quantile_diameter(s, 0.5));
    out += fmt::format("  {:<24} {:.6g} 1/m\n", "S_v", specific_surface(s));
  }
  if (p.psd.fine_mass_ratio >= 0) {
    std::vector<Real> d(s.n());
    for (std::size_t i = 0; i < s.n(); ++i) d[i] = 2 * s.radius[i];
    // The fine and coarse classes are separated by the geometric mean of the extreme sizes.
    const auto [dmin, dmax] = std::minmax_element(d.begin(), d.end());
    out += fmt::format("  {:<24} {:.4f} (target {:.4f})\n", "fine mass ratio M",
                       mass_fraction_finer(d, std::sqrt(*dmin * *dmax) * (1 + 1e-12)),
                       p.psd.fine_mass_ratio);
  }
  return out;
}

std::string pack_report(const packing::PackResult& r, const particles::Packing& cloud) {
  const dem::DemMeasures& m = r.final_measures;
  std::string out;
  auto row = [&](const char* name, const std::string& value) { out += fmt::format("  {:<24} {}\n", name, value); };
  row("cloud porosity", fmt::format("{:.4f}", particles::porosity(cloud)));
  row("growth factor", fmt::format("{:.5f} (final radius / cloud radius; the packing is scaled back to the PSD)",
                                   r.growth_factor));
  if (r.first_growth_porosity >= 0)
    row("growth friction", fmt::format("{:.4g} deg (growth at the material's friction ended at porosity {:.4f}, "
                                       "below the target)",
                                       r.growth_friction_angle * 180.0 / std::numbers::pi, r.first_growth_porosity));
  row("friction at target", fmt::format("{:.3f} deg (tan = {:.4g})", r.friction_angle * 180.0 / std::numbers::pi,
                                        std::tan(r.friction_angle)));
  row("mean stress", fmt::format("{:.5g} Pa (walls {:.5g} .. {:.5g} Pa)", m.mean_stress,
                                 *std::min_element(m.wall_stress.begin(), m.wall_stress.end()),
                                 *std::max_element(m.wall_stress.begin(), m.wall_stress.end())));
  row("unbalanced force", fmt::format("{:.3g}", m.unbalanced_force));
  row("coordination", fmt::format("{:.3f} (mechanical {:.3f})", m.coordination, m.mechanical_coordination));
  row("largest overlap", fmt::format("{:.3g} x the smaller radius", m.max_overlap_ratio));
  row("steps", fmt::format("{} ({} neighbour rebuilds)", r.steps, r.rebuilds));
  if (r.steps_discarded > 0)
    row("steps undone", fmt::format("{} more were run and undone ({} friction bisections, {} growth back-offs{})",
                                    r.steps_discarded, r.friction_bisections, r.growth_backoffs,
                                    r.first_growth_porosity >= 0 ? ", a growth given up" : ""));
  if (r.growth_backoffs > 0) {
    row("growth back-offs", fmt::format("{} (a sphere was crushed during growth; growth went back and the rate is x {:g})",
                                        r.growth_backoffs, r.growth_rate_scale()));
  }
  row("packing time", fmt::format("{:.2f} s ({:.3g} particle-steps/s, the undone steps included)", r.wall_seconds,
                                  static_cast<double>(r.steps + r.steps_discarded) *
                                      static_cast<double>(cloud.spheres.n()) / r.wall_seconds));
  return out;
}

}  // namespace p2f::sim::stage
