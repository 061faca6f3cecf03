#include "commands.hpp"
#include "report.hpp"

#include "config/scenario.hpp"
#include "core/timer.hpp"
#include "io/packing_file.hpp"
#include "io/results_file.hpp"
#include "packing/packer.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>

namespace p2f::app {

namespace {

std::string output_path(const io::OutputParams& out, const std::string& suffix) {
  return (std::filesystem::path(out.directory) / (out.name + suffix)).string();
}

}  // namespace

int run_scenario(const RunOptions& o, const Context& ctx) {
  Stopwatch total;
  const config::Scenario sc = config::load_scenario(o.scenario);
  add_log_file(output_path(sc.output, ".log"));
  spdlog::info("pore2field run {}", o.scenario);

  io::FileMetadata meta;
  meta.provenance = Provenance::current(ctx.argc, ctx.argv);
  meta.resolved_config = sc.resolved_yaml;

  // Stages of the default scenario: the loose cloud, then growth and lubrication to the
  // target porosity (docs/MODEL.md section 2). Results hold one frame per stage.
  Stopwatch clock;
  spdlog::info("stage 1/2: loose cloud of {} spheres at porosity {}", sc.cloud.n, sc.cloud.porosity);
  particles::Packing cloud;
  {
    Progress progress("loose cloud", sc.cloud.n, "spheres", ctx.verbosity.progress_style());
    cloud = particles::make_loose_cloud(sc.psd, sc.cloud, &progress);
  }
  spdlog::info("loose cloud placed in {:.2f} s", clock.seconds());
  spdlog::info("stage 2/2: growth and lubrication to porosity {} at {:.4g} Pa", sc.pack.target_porosity,
               sc.pack.target_stress);
  packing::PackResult packed;
  {
    Progress progress("packing (porosity)", 1000, "per mille", ctx.verbosity.progress_style());
    packed = packing::pack(cloud, sc.material, sc.dem, sc.pack, &progress);
  }
  const particles::Packing& packing = packed.packing;

  const std::string packing_h5 = output_path(sc.output, "_packing.h5");
  io::write_packing(packing_h5, packing, meta, packed.history);
  if (sc.output.write_text) io::write_packing_text(output_path(sc.output, "_packing.txt"), packing);

  const std::string results_h5 = output_path(sc.output, ".h5");
  io::ResultsWriter results(results_h5, meta);
  results.write_frame(0.0, 0, cloud.spheres);
  results.write_frame(packed.final_measures.time, packed.steps, packing.spheres);
  results.finish();

  fmt::print("pore2field run {}\n{}{}", o.scenario, packing_summary(packing), pack_report(packed, cloud));
  fmt::print("  {:<24} {}\n  {:<24} {}\n  {:<24} {:.2f} s\n", "packing file", packing_h5,
             "results file", results_h5, "wall time", total.seconds());
  if (!packed.status.ok()) {
    spdlog::error("{}", packed.status.message);
    return 1;
  }
  return 0;
}

}  // namespace p2f::app
