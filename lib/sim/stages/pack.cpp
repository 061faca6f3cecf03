// Stage `pack`: a loose cloud grown and lubricated to the target porosity (packing/packer.hpp).
#include "io/packing_file.hpp"
#include "packing/packer.hpp"
#include "particles/loose_cloud.hpp"
#include "sim/stages/context.hpp"
#include "sim/stages/pack_report.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>

namespace p2f::sim::stage {

StageReport pack(Context& c) {
  const RunSettings& in = c.settings;
  particles::Packing cloud;
  {
    Progress progress("loose cloud", in.cloud.n, "spheres", c.progress);
    cloud = particles::make_loose_cloud(in.psd, in.cloud, &progress);
  }
  spdlog::info("pack: {} spheres, cloud porosity {:.4f}; growth to {:.4g} Pa, then lubrication to porosity {}",
               cloud.spheres.n(), particles::porosity(cloud), in.pack.target_stress, in.pack.target_porosity);
  if (c.out) c.out->write_frame(0.0, 0, cloud.spheres);
  packing::PackResult packed;
  {
    Progress progress("packing (porosity)", 1000, "per mille", c.progress);
    packed = packing::pack(cloud, in.material, in.dem, in.pack, &progress);
  }
  Sample& s = c.sample;
  s.packing = packed.packing;
  s.engine.reset();
  if (c.out) c.out->write_frame(packed.final_measures.time, packed.steps, s.packing.spheres);
  // A diverged packing keeps its state for inspection beside the packing file, never in it.
  const bool usable = packed.status.ok() || packed.status.code == StatusCode::not_converged;
  const std::string file = c.packing_file.empty() ? c.output_path("_packing.h5") : c.packing_file;
  const std::string written =
      usable ? file : (std::filesystem::path(file).replace_extension("").string() + "_failed.h5");
  io::write_packing(written, s.packing, c.metadata, packed.history);
  if (in.output.write_text && usable)
    io::write_packing_text(std::filesystem::path(written).replace_extension(".txt").string(), s.packing);
  s.packing_changed = false;  // just written with its history
  StageReport rep{c.stage.name,
                  packing_summary(s.packing) + pack_report(packed, cloud) +
                      fmt::format("  {:<24} {}\n", "packing file", written),
                  packed.status};
  rep.packing_file = written;
  return rep;
}

}  // namespace p2f::sim::stage
