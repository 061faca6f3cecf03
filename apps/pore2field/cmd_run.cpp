#include "commands.hpp"

#include "config/scenario.hpp"
#include "core/error.hpp"
#include "core/timer.hpp"
#include "io/checkpoint_file.hpp"
#include "sim/stages.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <optional>

namespace p2f::app {

int run_scenario(const RunOptions& o, const Context& ctx) {
  Stopwatch total;
  if (o.scenario.empty() && o.restart.empty())
    throw InputError("pore2field run: give a scenario file, or --restart <checkpoint> (or both)");
  std::optional<sim::RestartPoint> restart;
  if (!o.restart.empty()) restart = sim::RestartPoint{o.restart, sim::read_run_checkpoint(o.restart)};
  // A restart runs the scenario stored in the checkpoint unless one is given.
  const std::string source = o.scenario.empty() ? o.restart + ":/metadata/resolved_config" : o.scenario;
  config::Scenario sc = o.scenario.empty() ? config::parse_scenario(restart->data.metadata.resolved_config, source)
                                           : config::load_scenario(o.scenario);
  if (restart) {
    if (!o.scenario.empty() && sc.resolved_yaml != restart->data.metadata.resolved_config)
      spdlog::warn("{} differs from the configuration {} was written with: the state comes from the checkpoint, "
                   "the settings from {} (a restart is exact only with the same settings)",
                   o.scenario, o.restart, o.scenario);
    sc.output.name += "_restart";  // the interrupted run's files stay as they are
  }
  add_log_file((std::filesystem::path(sc.output.directory) / (sc.output.name + ".log")).string());
  spdlog::info("pore2field run {}{}", source, restart ? " --restart " + o.restart : std::string());

  io::FileMetadata meta;
  meta.provenance = Provenance::current(ctx.argc, ctx.argv);
  meta.resolved_config = sc.resolved_yaml;
  const std::vector<sim::StageReport> reports = sim::run_stages(sc, meta, ctx.verbosity.progress_style(),
                                                                      restart ? &*restart : nullptr);
  fmt::print("pore2field run {}{}\n", source, restart ? " --restart " + o.restart : std::string());
  int failed = 0;
  for (const sim::StageReport& r : reports) {
    fmt::print("stage {}: {}\n{}", r.name, r.status.ok() ? "ok" : "FAILED", r.text);
    if (!r.status.ok()) {
      spdlog::error("stage {}: {}", r.name, r.status.message);
      failed = 1;
    }
  }
  const auto out = std::filesystem::path(sc.output.directory) / sc.output.name;
  fmt::print("  {:<24} {}.h5 (+ .xdmf), {}_packing.h5\n  {:<24} {:.2f} s\n", "results", out.string(), out.string(),
             "wall time", total.seconds());
  return failed;
}

}  // namespace p2f::app
