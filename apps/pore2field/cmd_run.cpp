#include "commands.hpp"

#include "config/scenario.hpp"
#include "core/timer.hpp"
#include "sim/stages.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>

namespace p2f::app {

int run_scenario(const RunOptions& o, const Context& ctx) {
  Stopwatch total;
  const config::Scenario sc = config::load_scenario(o.scenario);
  add_log_file((std::filesystem::path(sc.output.directory) / (sc.output.name + ".log")).string());
  spdlog::info("pore2field run {}", o.scenario);

  io::FileMetadata meta;
  meta.provenance = Provenance::current(ctx.argc, ctx.argv);
  meta.resolved_config = sc.resolved_yaml;
  const std::vector<sim::StageReport> reports = sim::run_stages(sc, meta, ctx.verbosity.progress_style());
  fmt::print("pore2field run {}\n", o.scenario);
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
