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
