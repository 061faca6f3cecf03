#pragma once
/// \file A loose cloud of non-overlapping spheres in a box (first step of the packer,
/// docs/model.md section 2).

#include "particles/packing.hpp"
#include "particles/psd.hpp"

#include "core/progress.hpp"

#include <cstdint>
#include <vector>

namespace p2f::particles {

/// Parameters of the loose cloud (YAML section `cloud`).
struct LooseCloudParams {
  /// Number of spheres [-], >= 1.
  std::int64_t n = 2000;
  /// Target porosity of the cloud [-], in (0.5, 1): 0.7 is loose enough for random placement.
  Real porosity = 0.7;
  /// Box edge ratios x:y:z [-], each > 0; the box volume follows from the porosity.
  Vec3 aspect = Vec3(1.0, 1.0, 1.0);
  /// Seed of the random generator [-].
  std::uint64_t seed = 1;
  /// Periodic axes of the box (0, 1, 2): a periodic cell along them (no walls), for the packer
  /// and the packing it writes.
  std::vector<int> periodic;

  void validate() const;
};

/// Places the spheres (diameters drawn from `psd`) at random in a box of the requested
/// aspect whose volume gives the requested porosity, without overlaps and fully inside the box
/// (random sequential addition, largest first, with a uniform grid sized by the smallest sphere
/// and multi-cell stamping of the large ones). Throws RunError if a sphere cannot be placed after
/// many attempts (porosity too low for random placement). `progress`, when given, is told the
/// number of spheres placed. The packing's periodic axes are `params.periodic`.
Packing make_loose_cloud(const PsdParams& psd, const LooseCloudParams& params, Progress* progress = nullptr);

}  // namespace p2f::particles
