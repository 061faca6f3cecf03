#include "commands.hpp"
#include "report.hpp"

#include "core/timer.hpp"
#include "io/packing_file.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

namespace p2f::app {

int perm(const PermOptions& o, const Context&) {
  Stopwatch clock;
  const particles::Packing packing = io::read_packing_any(o.packing);
  const double read_s = clock.seconds();
  if (o.json) {
    fmt::print("{{\"file\": \"{}\", \"n\": {}, \"porosity\": {:.17g}, \"read_s\": {:.6f}, "
               "\"permeability\": null}}\n",
               o.packing, packing.spheres.n(), particles::porosity(packing), read_s);
  } else {
    fmt::print("pore2field perm {}\n{}  {:<24} {:.3f} s\n", o.packing, packing_summary(packing), "read",
               read_s);
  }
  spdlog::error("perm: the PFV permeability solver is not part of this build yet");
  return 1;
}

}  // namespace p2f::app
