// Rules of the particles Params structs (PsdParams, LooseCloudParams). Each broken rule throws
// an InputError without location, `psd.fine_mass_ratio = 1.5 (must be in [0, 1])`; the config
// reader prefixes the file and the line of the section.

#include "core/error.hpp"
#include "particles/loose_cloud.hpp"
#include "particles/material.hpp"
#include "particles/psd.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace p2f::particles {
namespace {

std::string list_text(const std::vector<Real>& values) {
  constexpr std::size_t max_shown = 8;
  if (values.size() <= max_shown) return fmt::format("[{}]", fmt::join(values, ", "));
  return fmt::format("[{}, ... ({} values)]",
                     fmt::join(values.begin(), values.begin() + max_shown, ", "), values.size());
}

std::string item_key(const char* key, std::size_t i) { return fmt::format("{}[{}]", key, i); }

void require_positive(const std::string& key, Real value) {
  if (!std::isfinite(value)) throw input_error({}, key, fmt::format("{}", value), "must be finite");
  if (value <= 0.0) throw input_error({}, key, fmt::format("{}", value), "must be > 0");
}

void require_fraction(const std::string& key, Real value) {
  if (!(value >= 0.0 && value <= 1.0)) {
    throw input_error({}, key, fmt::format("{}", value), "must be in [0, 1]");
  }
}

void require_ordered_range(const char* min_key, Real min, const char* max_key, Real max) {
  if (min > max) {
    throw input_error({}, min_key, fmt::format("{}", min),
                      fmt::format("must be <= {} = {}", max_key, max));
  }
}

/// Diameters > 0, strictly increasing.
void validate_sieve_diameters(const std::vector<Real>& d) {
  for (std::size_t i = 0; i < d.size(); ++i) {
    require_positive(item_key("psd.sieve_diameters", i), d[i]);
    if (i > 0 && !(d[i] > d[i - 1])) {
      throw input_error({}, item_key("psd.sieve_diameters", i), fmt::format("{}", d[i]),
                        fmt::format("must be > psd.sieve_diameters[{}] = {}: the sieve diameters "
                                    "must be strictly increasing",
                                    i - 1, d[i - 1]));
    }
  }
}

/// Passing fractions in [0, 1], non-decreasing, the last one 1.
void validate_sieve_passing(const std::vector<Real>& p) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    require_fraction(item_key("psd.sieve_passing", i), p[i]);
    if (i > 0 && p[i] < p[i - 1]) {
      throw input_error({}, item_key("psd.sieve_passing", i), fmt::format("{}", p[i]),
                        fmt::format("must be >= psd.sieve_passing[{}] = {}: a cumulative curve "
                                    "cannot decrease",
                                    i - 1, p[i - 1]));
    }
  }
  if (!p.empty() && p.back() != 1.0) {
    throw input_error({}, item_key("psd.sieve_passing", p.size() - 1), fmt::format("{}", p.back()),
                      "the last value must be 1: every grain passes the largest sieve");
  }
}

/// The sieve curve: both lists the same length (>= 2), then each list's own rules.
void validate_sieve_curve(const PsdParams& psd) {
  const std::vector<Real>& d = psd.sieve_diameters;
  const std::vector<Real>& p = psd.sieve_passing;
  if (d.size() < 2) {
    throw input_error({}, "psd.sieve_diameters", list_text(d),
                      psd.kind == PsdKind::sieve
                          ? "must have at least 2 values when psd.kind = sieve"
                          : "must have at least 2 values (or none)");
  }
  if (p.size() != d.size()) {
    throw input_error(
        {}, "psd.sieve_passing", list_text(p),
        fmt::format("must have as many values as psd.sieve_diameters ({})", d.size()));
  }
  validate_sieve_diameters(d);
  validate_sieve_passing(p);
  if (psd.kind == PsdKind::sieve && p.front() >= 1.0) {
    throw input_error({}, "psd.sieve_passing[0]", fmt::format("{}", p.front()),
                      "must be < 1: some mass must lie between the smallest and the largest "
                      "sieve");
  }
}

}  // namespace

void PsdParams::validate() const {
  require_positive("psd.diameter", diameter);
  require_positive("psd.fine_diameter_min", fine_diameter_min);
  require_positive("psd.fine_diameter_max", fine_diameter_max);
  require_positive("psd.coarse_diameter_min", coarse_diameter_min);
  require_positive("psd.coarse_diameter_max", coarse_diameter_max);
  require_ordered_range("psd.fine_diameter_min", fine_diameter_min, "psd.fine_diameter_max",
                        fine_diameter_max);
  require_ordered_range("psd.coarse_diameter_min", coarse_diameter_min, "psd.coarse_diameter_max",
                        coarse_diameter_max);
  require_fraction("psd.fine_mass_ratio", fine_mass_ratio);
  if (kind == PsdKind::bidisperse && fine_diameter_max > coarse_diameter_min) {
    throw input_error({}, "psd.fine_diameter_max", fmt::format("{}", fine_diameter_max),
                      fmt::format("must be <= psd.coarse_diameter_min = {}: the fine and coarse "
                                  "classes must not overlap",
                                  coarse_diameter_min));
  }
  if (kind == PsdKind::sieve || !sieve_diameters.empty() || !sieve_passing.empty()) {
    validate_sieve_curve(*this);
  }
}

void LooseCloudParams::validate() const {
  if (n < 1) throw input_error({}, "cloud.n", fmt::format("{}", n), "must be >= 1");
  for (std::size_t k = 0; k < periodic.size(); ++k)
    if (periodic[k] < 0 || periodic[k] > 2)
      throw input_error({}, fmt::format("cloud.periodic[{}]", k), fmt::format("{}", periodic[k]), "must be 0, 1 or 2");
  if (!(porosity > 0.5 && porosity < 1.0)) {
    throw input_error({}, "cloud.porosity", fmt::format("{}", porosity), "must be in (0.5, 1)");
  }
  for (int i = 0; i < 3; ++i) {
    if (!(std::isfinite(aspect[i]) && aspect[i] > 0.0)) {
      throw input_error({}, fmt::format("cloud.aspect[{}]", i), fmt::format("{}", aspect[i]),
                        "must be finite and > 0");
    }
  }
}

void Material::validate() const {
  require_positive("material.density", density);
  require_positive("material.young_modulus", young_modulus);
  require_fraction("material.stiffness_ratio", stiffness_ratio);
  if (!(friction_angle >= 0.0 && friction_angle < std::numbers::pi / 2)) {
    throw input_error({}, "material.friction_angle", fmt::format("{} rad", friction_angle),
                      "must be in [0, 90) deg");
  }
}

}  // namespace p2f::particles
