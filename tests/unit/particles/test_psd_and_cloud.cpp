#include "core/error.hpp"
#include "particles/loose_cloud.hpp"
#include "particles/psd.hpp"

#include <catch2/catch.hpp>

#include <algorithm>

using namespace p2f;
using namespace p2f::particles;

namespace {

PsdParams paper_mixture(double M) {
  PsdParams p;
  p.kind = PsdKind::bidisperse;
  p.fine_mass_ratio = M;
  return p;  // defaults are the paper's 0.50-0.63 mm and 2.80-3.15 mm classes
}

}  // namespace

TEST_CASE("particles: bidisperse sampling meets the fine mass ratio", "[particles]") {
  std::mt19937_64 rng(42);
  for (double M : {0.0, 0.1, 0.3, 0.5, 0.9, 1.0}) {
    const auto d = sample_diameters(paper_mixture(M), 2000, rng);
    REQUIRE(d.size() == 2000);
    // A coarse sphere weighs ~150 fine ones, so a finite sample can only approach M in steps
    // of one coarse sphere's share of the mass (large when coarse spheres are few, M near 1):
    // the sample must be within that share, plus 0.5 % for the drawn sizes.
    double total = 0, largest = 0;
    for (double x : d) {
      total += x * x * x;
      largest = std::max(largest, x * x * x);
    }
    CHECK(mass_fraction_finer(d, 1e-3) == Approx(M).margin(largest / total + 0.005));
    for (double x : d) CHECK(((x >= 0.50e-3 && x <= 0.63e-3) || (x >= 2.80e-3 && x <= 3.15e-3)));
  }
}

TEST_CASE("particles: sieve sampling follows the cumulative mass curve", "[particles]") {
  PsdParams p;
  p.kind = PsdKind::sieve;
  p.sieve_diameters = {1e-3, 2e-3, 4e-3};
  p.sieve_passing = {0.0, 0.4, 1.0};
  std::mt19937_64 rng(3);
  const auto d = sample_diameters(p, 5000, rng);
  CHECK(mass_fraction_finer(d, 2e-3) == Approx(0.4).margin(0.02));
  CHECK(*std::min_element(d.begin(), d.end()) >= 1e-3);
  CHECK(*std::max_element(d.begin(), d.end()) <= 4e-3);
}

TEST_CASE("particles: sampling is reproducible for a seed", "[particles]") {
  std::mt19937_64 a(7), b(7), c(8);
  const auto da = sample_diameters(paper_mixture(0.3), 500, a);
  CHECK(da == sample_diameters(paper_mixture(0.3), 500, b));
  CHECK(da != sample_diameters(paper_mixture(0.3), 500, c));
}

TEST_CASE("particles: a loose cloud has no overlap, stays in the box and hits its porosity",
          "[particles]") {
  LooseCloudParams cloud;
  cloud.n = 1500;
  cloud.porosity = 0.7;
  cloud.aspect = Vec3(1.0, 1.0, 2.0);
  const Packing p = make_loose_cloud(paper_mixture(0.3), cloud);
  const auto& s = p.spheres;
  REQUIRE(s.n() == 1500);
  REQUIRE(s.check_invariants());
  CHECK(p.box.size().z() == Approx(2.0 * p.box.size().x()));
  // The box is sized from the sampled volume, so the porosity is met to round-off.
  CHECK(porosity(p) == Approx(0.7).epsilon(1e-12));
  for (std::size_t i = 0; i < s.n(); ++i) {
    CHECK(((s.position[i].array() - s.radius[i]) >= p.box.lo.array()).all());
    CHECK(((s.position[i].array() + s.radius[i]) <= p.box.hi.array()).all());
  }
  std::size_t overlaps = 0;
  for (std::size_t i = 0; i < s.n(); ++i)
    for (std::size_t j = i + 1; j < s.n(); ++j)
      if ((s.position[i] - s.position[j]).norm() < s.radius[i] + s.radius[j]) ++overlaps;
  CHECK(overlaps == 0);
}

TEST_CASE("particles: a loose cloud is identical for the same seed", "[particles]") {
  LooseCloudParams cloud;
  cloud.n = 300;
  const Packing a = make_loose_cloud(paper_mixture(0.5), cloud);
  const Packing b = make_loose_cloud(paper_mixture(0.5), cloud);
  CHECK(a.spheres.position == b.spheres.position);
  CHECK(a.spheres.radius == b.spheres.radius);
  cloud.seed = 2;
  CHECK(make_loose_cloud(paper_mixture(0.5), cloud).spheres.position != a.spheres.position);
}

TEST_CASE("particles: a cloud too dense for random placement fails with a clear message",
          "[particles]") {
  PsdParams mono;
  mono.kind = PsdKind::monodisperse;
  LooseCloudParams cloud;
  cloud.n = 200;
  cloud.porosity = 0.52;  // random sequential addition jams near a solid fraction of 0.38
  CHECK_THROWS_WITH(make_loose_cloud(mono, cloud), Catch::Contains("too low for random placement"));
}
