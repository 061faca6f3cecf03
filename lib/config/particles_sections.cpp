// YAML sections of lib/particles: `psd` and `cloud` (keys = field names, docs/config.md).

#include "config/detail/sections.hpp"

namespace p2f::config::detail {

void read_section(MapReader& r, particles::PsdParams& p) {
  using particles::PsdKind;
  r.enumeration("kind", p.kind,
                {{"monodisperse", PsdKind::monodisperse},
                 {"bidisperse", PsdKind::bidisperse},
                 {"sieve", PsdKind::sieve}});
  r.quantity("diameter", p.diameter, units::length, Positive{});
  r.number("fine_mass_ratio", p.fine_mass_ratio, InRange{0.0, 1.0});
  r.quantity("fine_diameter_min", p.fine_diameter_min, units::length, Positive{});
  r.quantity("fine_diameter_max", p.fine_diameter_max, units::length, Positive{});
  r.quantity("coarse_diameter_min", p.coarse_diameter_min, units::length, Positive{});
  r.quantity("coarse_diameter_max", p.coarse_diameter_max, units::length, Positive{});
  r.quantity_list("sieve_diameters", p.sieve_diameters, units::length, Positive{});
  r.number_list("sieve_passing", p.sieve_passing, InRange{0.0, 1.0});
  r.finish();
  r.check([&] { p.validate(); });
}

void read_section(MapReader& r, particles::LooseCloudParams& p) {
  r.integer("n", p.n, AtLeast{1});
  r.number("porosity", p.porosity, InOpenRange{0.5, 1.0});
  r.vec3("aspect", p.aspect, Positive{});
  r.integer("seed", p.seed);
  std::vector<double> periodic(p.periodic.begin(), p.periodic.end());
  r.number_list("periodic", periodic, InRange{0, 2});
  p.periodic.assign(periodic.begin(), periodic.end());
  r.finish();
  r.check([&] { p.validate(); });
}

}  // namespace p2f::config::detail
