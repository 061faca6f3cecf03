// `pore2field pack pack.yaml [-o p.h5]`: the scenario's pack stage alone, its packing written to
// -o (default `<output.directory>/<output.name>_packing.h5`).
#include "commands.hpp"

#include "config/scenario.hpp"
#include "core/timer.hpp"
#include "sim/stages.hpp"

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
  if (!std::filesystem::path(out).parent_path().empty()) std::filesystem::create_directories(std::filesystem::path(out).parent_path());
  add_log_file(std::filesystem::path(out).replace_extension(".log").string());
  io::FileMetadata meta;
  meta.provenance = Provenance::current(ctx.argc, ctx.argv);
  meta.resolved_config = sc.resolved_yaml;
  sim::StageParams stage;
  stage.name = "pack";
  stage.kind = sim::StageKind::pack;
  sim::Sample sample;
  const sim::StageReport r = sim::run_stage(sc, stage, sample, meta, ctx.verbosity.progress_style(), {nullptr, out});
  fmt::print("pore2field pack {}\n{}  {:<24} {:.2f} s\n", o.config, r.text, "wall time", clock.seconds());
  if (!r.status.ok()) {
    spdlog::error("{}", r.status.message);
    return 1;
  }
  return 0;
}

}  // namespace p2f::app
