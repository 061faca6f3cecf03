#include "particles/loose_cloud.hpp"
#include "pfv/detail/throat.hpp"
#include "pfv/pore_geometry.hpp"
#include "triangulation/triangulate.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>

using namespace p2f;
using namespace p2f::pfv;

namespace {

particles::Packing cloud(std::int64_t n, double porosity, std::uint64_t seed, particles::PsdKind kind) {
  particles::PsdParams psd;
  psd.kind = kind;
  particles::LooseCloudParams c;
  c.n = n;
  c.porosity = porosity;
  c.seed = seed;
  return particles::make_loose_cloud(psd, c);
}

}  // namespace

TEST_CASE("pfv: cells and boundary prisms tile the box exactly", "[pfv]") {
  for (auto kind : {particles::PsdKind::monodisperse, particles::PsdKind::bidisperse}) {
    const auto p = cloud(600, 0.7, 3, kind);
    const auto mesh = triangulation::triangulate(p);
    const auto g = compute_pore_geometry(mesh, p.spheres, FlowParams{});
    const double total = std::accumulate(g.volume.begin(), g.volume.end(), 0.0);
    // Round-off only: the boundary regions are exact prisms between the hull and the walls.
    CHECK(total == Approx(p.box.volume()).epsilon(1e-10));
    // Spheres lie inside the box without overlaps: the cell sectors add up to the solid.
    double solid = 0;
    for (std::size_t k = 0; k < g.volume.size(); ++k) solid += g.volume[k] - g.void_volume[k];
    CHECK(solid == Approx((1 - particles::porosity(p)) * p.box.volume()).epsilon(1e-10));
    CHECK(g.n_negative_void == 0);
  }
}
