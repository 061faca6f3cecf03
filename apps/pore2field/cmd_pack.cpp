#include "commands.hpp"
#include "report.hpp"

#include "config/scenario.hpp"
#include "core/timer.hpp"
#include "io/packing_file.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>

namespace p2f::app {

int pack(const PackOptions& o, const Context& ctx) {
  Stopwatch clock;
  const config::Scenario sc = config::load_scenario(o.config);
  const std::string out = o.output.empty()
                              ? (std::filesystem::path(sc.output.directory) / (sc.output.name + "_packing.h5")).string()
                              : o.output;
  add_log_file(std::filesystem::path(out).replace_extension(".log").string());
  io::FileMetadata meta;
  meta.provenance = Provenance::current(ctx.argc, ctx.argv);
  meta.resolved_config = sc.resolved_yaml;

  // The generator's first stage. Growth and lubrication (docs/MODEL.md section 2) compact the
  // cloud to the target porosity; until they exist the loose cloud is what `pack` produces, and
  // the output says so.
  Progress progress("loose cloud", sc.cloud.n, "spheres", ctx.verbosity.progress_style());
  particles::Packing packing = particles::make_loose_cloud(sc.psd, sc.cloud, &progress);
  spdlog::warn("pack: growth-and-lubrication compaction is not available yet; writing the loose "
               "cloud (porosity {})", sc.cloud.porosity);
  io::write_packing(out, packing, meta);
  fmt::print("pore2field pack {}\n{}  {:<24} {}\n  {:<24} {:.2f} s\n", o.config, packing_summary(packing),
             "packing file", out, "wall time", clock.seconds());
  return 0;
}

}  // namespace p2f::app
