#include "particles/loose_cloud.hpp"

#include "core/error.hpp"
#include "core/memory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <random>

namespace p2f::particles {

namespace {

/// Uniform grid over the box in which every placed sphere is registered in every cell its
/// bounding cube touches (linked lists in flat arrays: no per-cell allocation). Cell size is
/// chosen for about two cells per sphere, so the small spheres, which are the many, see only a
/// few neighbours each, while a large sphere is registered in (2R/h + 1)^3 cells.
class PlacementGrid {
 public:
  PlacementGrid(const Box& box, std::size_t n_spheres) : lo_(box.lo) {
    const Real cells_wanted = std::max<Real>(8.0, 2.0 * static_cast<Real>(n_spheres));
    h_ = std::cbrt(box.volume() / cells_wanted);
    for (int d = 0; d < 3; ++d)
      dims_[d] = std::max<long>(1, static_cast<long>(std::ceil(box.size()[d] / h_)));
    head_.assign(static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]), -1);
  }

  /// True when a sphere (c, r) overlaps none of the registered spheres.
  bool is_free(const Vec3& c, Real r, const ParticleSet& s) const {
    std::array<long, 3> a{}, b{};
    range(c, r, a, b);
    for (long i = a[0]; i <= b[0]; ++i)
      for (long j = a[1]; j <= b[1]; ++j)
        for (long k = a[2]; k <= b[2]; ++k)
          for (long e = head_[index(i, j, k)]; e >= 0; e = next_[e]) {
            const auto q = static_cast<std::size_t>(owner_[e]);
            const Real reach = r + s.radius[q];
            if ((s.position[q] - c).squaredNorm() < reach * reach) return false;
          }
    return true;
  }

  /// Registers sphere `q` at (c, r).
  void insert(const Vec3& c, Real r, std::size_t q) {
    std::array<long, 3> a{}, b{};
    range(c, r, a, b);
    for (long i = a[0]; i <= b[0]; ++i)
      for (long j = a[1]; j <= b[1]; ++j)
        for (long k = a[2]; k <= b[2]; ++k) {
          const std::size_t cell = index(i, j, k);
          owner_.push_back(static_cast<long>(q));
          next_.push_back(head_[cell]);
          head_[cell] = static_cast<long>(owner_.size()) - 1;
        }
  }

 private:
  void range(const Vec3& c, Real r, std::array<long, 3>& a, std::array<long, 3>& b) const {
    for (int d = 0; d < 3; ++d) {
      a[d] = std::clamp(static_cast<long>(std::floor((c[d] - r - lo_[d]) / h_)), 0L, dims_[d] - 1);
      b[d] = std::clamp(static_cast<long>(std::floor((c[d] + r - lo_[d]) / h_)), 0L, dims_[d] - 1);
    }
  }
  std::size_t index(long i, long j, long k) const {
    return static_cast<std::size_t>((i * dims_[1] + j) * dims_[2] + k);
  }

  Vec3 lo_;
  Real h_ = 1.0;
  std::array<long, 3> dims_{1, 1, 1};
  std::vector<long> head_, next_, owner_;
};

}  // namespace

Packing make_loose_cloud(const PsdParams& psd, const LooseCloudParams& params, Progress* progress) {
  psd.validate();
  params.validate();
  std::mt19937_64 rng(params.seed);
  // A sphere's DEM state (five vectors, three scalars, an id) and its ~6 contacts with their
  // history take over 500 bytes: refuse before allocating what the machine cannot hold.
  check_fits_in_memory(fmt::format("cloud.n = {}", params.n), static_cast<std::uint64_t>(params.n), 500);
  std::vector<Real> diameters = sample_diameters(psd, static_cast<std::size_t>(params.n), rng);

  Real solid = 0.0;
  for (Real d : diameters) solid += sphere_volume(0.5 * d);
  const Real box_volume = solid / (1.0 - params.porosity);
  const Real scale = std::cbrt(box_volume / params.aspect.prod());
  Packing packing;
  packing.box.lo = Vec3::Zero();
  packing.box.hi = params.aspect * scale;
  for (int a : params.periodic) packing.periodic[static_cast<std::size_t>(a)] = true;
  packing.psd.kind = to_string(psd.kind);
  packing.psd.fine_mass_ratio = psd.kind == PsdKind::bidisperse ? psd.fine_mass_ratio : -1.0;
  packing.psd.diameters = psd.sieve_diameters;
  packing.psd.passing = psd.sieve_passing;

  // Largest first: the small spheres fill the gaps left between the large ones.
  std::sort(diameters.begin(), diameters.end(), std::greater<>());
  const Real r_max = 0.5 * diameters.front();
  if ((packing.box.size().array() <= 2.0 * r_max).any())
    throw InputError(fmt::format(
        "cloud: the box ({:.4g} x {:.4g} x {:.4g} m) is too small for the largest sphere "
        "(d = {:.4g} m); use more spheres or a less elongated aspect",
        packing.box.size()[0], packing.box.size()[1], packing.box.size()[2], diameters.front()));

  PlacementGrid grid(packing.box, diameters.size());
  std::uniform_real_distribution<Real> u(0.0, 1.0);
  constexpr int max_attempts = 200000;
  auto& s = packing.spheres;
  for (Real d : diameters) {
    const Real r = 0.5 * d;
    const Vec3 span = packing.box.size() - Vec3::Constant(2.0 * r);
    bool placed = false;
    for (int attempt = 0; attempt < max_attempts && !placed; ++attempt) {
      const Vec3 c = packing.box.lo + Vec3::Constant(r) +
                     Vec3(u(rng) * span[0], u(rng) * span[1], u(rng) * span[2]);
      if (!grid.is_free(c, r, s)) continue;
      grid.insert(c, r, s.add(c, r));
      placed = true;
    }
    if (progress && s.n() % 1024 == 0) progress->update(static_cast<std::int64_t>(s.n()));
    if (!placed)
      throw RunError(fmt::format(
          "cloud: could not place sphere {} of {} (d = {:.4g} m) without overlap after {} random "
          "attempts; the porosity {} is too low for random placement (equal spheres jam near a "
          "solid fraction of 0.38: use a porosity of 0.7 or more)",
          s.n() + 1, diameters.size(), d, max_attempts, params.porosity));
  }
  if (progress) progress->finish();
  // Shuffle the order so that ids do not encode size.
  std::vector<std::size_t> order(s.n());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  s.permute(order);
  for (std::size_t i = 0; i < s.n(); ++i) s.id[i] = static_cast<ParticleId>(i);
  return packing;
}

}  // namespace p2f::particles
