// Stage `pack`: a loose cloud grown and lubricated to the target porosity (packing/packer.hpp).
#include "io/packing_file.hpp"
#include "packing/packer.hpp"
#include "particles/loose_cloud.hpp"
#include "sim/stages/context.hpp"

#include <fmt/format.h>

namespace p2f::sim::stage {

StageReport pack(Context& c) {
  const RunSettings& in = c.settings;
  particles::Packing cloud;
  {
    Progress progress("loose cloud", in.cloud.n, "spheres", c.progress);
    cloud = particles::make_loose_cloud(in.psd, in.cloud, &progress);
  }
  c.out.write_frame(0.0, 0, cloud.spheres);
  packing::PackResult packed;
  {
    Progress progress("packing (porosity)", 1000, "per mille", c.progress);
    packed = packing::pack(cloud, in.material, in.dem, in.pack, &progress);
  }
  Sample& s = c.sample;
  s.packing = packed.packing;
  s.engine.reset();
  c.out.write_frame(packed.final_measures.time, packed.steps, s.packing.spheres);
  io::write_packing(c.output_path("_packing.h5"), s.packing, c.metadata, packed.history);
  if (in.output.write_text) io::write_packing_text(c.output_path("_packing.txt"), s.packing);
  s.packing_changed = false;  // just written with its history
  return {c.stage.name,
          fmt::format("  {:<24} {} spheres, porosity {:.4f} (target {:.4f}), {} steps, {:.1f} s\n", "packed",
                      s.packing.spheres.n(), particles::porosity(s.packing), in.pack.target_porosity, packed.steps,
                      packed.wall_seconds),
          packed.status};
}

}  // namespace p2f::sim::stage
