#include "report.hpp"

#include "particles/psd.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace p2f::app {

std::string packing_summary(const particles::Packing& p) {
  using namespace particles;
  const auto& s = p.spheres;
  const Vec3 size = p.box.size();
  std::string out;
  out += fmt::format("  {:<24} {}\n", "spheres", s.n());
  out += fmt::format("  {:<24} {:.6g} x {:.6g} x {:.6g} m\n", "box", size[0], size[1], size[2]);
  out += fmt::format("  {:<24} {:.6f}\n", "porosity", porosity(p));
  if (p.target_porosity >= 0) out += fmt::format("  {:<24} {:.6f}\n", "target porosity", p.target_porosity);
  if (!s.empty()) {
    const auto [rmin, rmax] = std::minmax_element(s.radius.begin(), s.radius.end());
    out += fmt::format("  {:<24} {:.6g} .. {:.6g} m\n", "diameter range", 2 * *rmin, 2 * *rmax);
    out += fmt::format("  {:<24} {:.6g} m\n", "d10 (by mass)", mass_quantile_diameter(s, 0.1));
    out += fmt::format("  {:<24} {:.6g} m\n", "d50 (by mass)", mass_quantile_diameter(s, 0.5));
    out += fmt::format("  {:<24} {:.6g} 1/m\n", "S_v", specific_surface(s));
  }
  if (p.psd.fine_mass_ratio >= 0) {
    std::vector<Real> d(s.n());
    for (std::size_t i = 0; i < s.n(); ++i) d[i] = 2 * s.radius[i];
    // The fine and coarse classes are separated by the geometric mean of the extreme sizes.
    const auto [dmin, dmax] = std::minmax_element(d.begin(), d.end());
    out += fmt::format("  {:<24} {:.4f} (target {:.4f})\n", "fine mass ratio M",
                       mass_fraction_finer(d, std::sqrt(*dmin * *dmax) * (1 + 1e-12)),
                       p.psd.fine_mass_ratio);
  }
  return out;
}

}  // namespace p2f::app
