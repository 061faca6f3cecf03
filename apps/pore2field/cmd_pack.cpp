#include "commands.hpp"
#include "report.hpp"

#include "config/scenario.hpp"
#include "core/timer.hpp"
#include "io/packing_file.hpp"
#include "packing/packer.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <numbers>

namespace p2f::app {
namespace {

std::string pack_report(const packing::PackResult& r, const particles::Packing& cloud) {
  const dem::DemMeasures& m = r.final_measures;
  std::string out;
  auto row = [&](const char* name, const std::string& value) { out += fmt::format("  {:<24} {}\n", name, value); };
  row("cloud porosity", fmt::format("{:.4f}", particles::porosity(cloud)));
  row("growth factor", fmt::format("{:.5f} (final radius / cloud radius; the packing is scaled back to the PSD)",
                                   r.growth_factor));
  row("friction at target", fmt::format("{:.3f} deg (tan = {:.4g})", r.friction_angle * 180.0 / std::numbers::pi,
                                        std::tan(r.friction_angle)));
  row("mean stress", fmt::format("{:.5g} Pa (walls {:.5g} .. {:.5g} Pa)", m.mean_stress,
                                 *std::min_element(m.wall_stress.begin(), m.wall_stress.end()),
                                 *std::max_element(m.wall_stress.begin(), m.wall_stress.end())));
  row("unbalanced force", fmt::format("{:.3g}", m.unbalanced_force));
  row("coordination", fmt::format("{:.3f} (mechanical {:.3f})", m.coordination, m.mechanical_coordination));
  row("largest overlap", fmt::format("{:.3g} x the smaller radius", m.max_overlap_ratio));
  row("steps", fmt::format("{} ({} neighbour rebuilds)", r.steps, r.rebuilds));
  row("packing time", fmt::format("{:.2f} s ({:.3g} particle-steps/s)", r.wall_seconds,
                                  static_cast<double>(r.steps) * static_cast<double>(cloud.spheres.n()) / r.wall_seconds));
  return out;
}

}  // namespace

int pack(const PackOptions& o, const Context& ctx) {
  Stopwatch clock;
  const config::Scenario sc = config::load_scenario(o.config);
  const std::string out = o.output.empty()
                              ? (std::filesystem::path(sc.output.directory) / (sc.output.name + "_packing.h5")).string()
                              : o.output;
  if (!std::filesystem::path(out).parent_path().empty()) std::filesystem::create_directories(std::filesystem::path(out).parent_path());
  add_log_file(std::filesystem::path(out).replace_extension(".log").string());
  io::FileMetadata meta;
  meta.provenance = Provenance::current(ctx.argc, ctx.argv);
  meta.resolved_config = sc.resolved_yaml;

  particles::Packing cloud;
  {
    Progress progress("loose cloud", sc.cloud.n, "spheres", ctx.verbosity.progress_style());
    cloud = particles::make_loose_cloud(sc.psd, sc.cloud, &progress);
  }
  spdlog::info("pack: {} spheres, cloud porosity {:.4f}; growth to {:.4g} Pa, then lubrication to porosity {}",
               cloud.spheres.n(), particles::porosity(cloud), sc.pack.target_stress, sc.pack.target_porosity);
  packing::PackResult r;
  {
    Progress progress("packing (porosity)", 1000, "per mille", ctx.verbosity.progress_style());
    r = packing::pack(cloud, sc.material, sc.dem, sc.pack, &progress);
  }
  const bool usable = r.status.ok() || r.status.code == StatusCode::not_converged;
  // A diverged run keeps its state for inspection beside the requested file, never in it.
  const std::string written = usable ? out : (std::filesystem::path(out).replace_extension("").string() + "_failed.h5");
  io::write_packing(written, r.packing, meta, r.history);
  if (sc.output.write_text && usable) {
    io::write_packing_text(std::filesystem::path(written).replace_extension(".txt").string(), r.packing);
  }
  fmt::print("pore2field pack {}\n{}{}  {:<24} {}\n  {:<24} {:.2f} s\n", o.config, packing_summary(r.packing),
             pack_report(r, cloud), "packing file", written, "wall time", clock.seconds());
  if (!r.status.ok()) {
    spdlog::error("{}", r.status.message);
    return 1;
  }
  return 0;
}

}  // namespace p2f::app
