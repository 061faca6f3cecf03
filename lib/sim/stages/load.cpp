// Stage `load`: the sample read from a packing file (HDF5 or `x y z r` text).
#include "io/packing_file.hpp"
#include "sim/stages/context.hpp"

#include <fmt/format.h>

namespace p2f::sim::stage {

StageReport load(Context& c) {
  Sample& s = c.sample;
  s.packing = io::read_packing_any(c.stage.packing);
  s.engine.reset();
  if (c.out) c.out->write_frame(0.0, 0, s.packing.spheres);
  return {c.stage.name,
          fmt::format("  {:<24} {} spheres from {}, porosity {:.4f}\n", "loaded", s.packing.spheres.n(),
                      c.stage.packing, particles::porosity(s.packing)),
          {}};
}

}  // namespace p2f::sim::stage
