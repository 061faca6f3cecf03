#include "dem/broad_phase.hpp"
#include "dem/contacts.hpp"

#include <catch2/catch.hpp>

#include <random>

using namespace p2f;
using namespace p2f::dem;

namespace {

/// Random spheres in a unit box, radii r_fine or ratio x r_fine (a fraction `coarse` of them).
void random_spheres(std::size_t n, Real ratio, Real coarse, std::uint64_t seed, std::vector<Vec3>& x,
                    std::vector<Real>& r) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<Real> u(0.0, 1.0);
  x.clear();
  r.clear();
  for (std::size_t i = 0; i < n; ++i) {
    x.emplace_back(u(rng), u(rng), u(rng));
    r.push_back((u(rng) < coarse ? ratio : 1.0) * 0.01 * (1.0 + 0.2 * u(rng)));
  }
}

}  // namespace

TEST_CASE("dem: hierarchical grid finds exactly the brute-force candidate pairs", "[dem]") {
  for (Real ratio : {1.0, 5.0, 10.0}) {
    std::vector<Vec3> x;
    std::vector<Real> r;
    random_spheres(1500, ratio, 0.05, 7, x, r);
    const Real margin = 0.002;
    BroadPhaseStats stats;
    const CandidatePairs fast = find_candidate_pairs(x, r, margin, 2, &stats);
    const CandidatePairs slow = find_candidate_pairs_brute_force(x, r, margin);
    INFO("size ratio " << ratio << ", levels " << stats.n_levels);
    REQUIRE(fast.size() > 0);
    CHECK(fast.first == slow.first);
    CHECK(fast.second == slow.second);
    CHECK(stats.n_levels == (ratio == 1.0 ? 1 : 2));
  }
}

TEST_CASE("dem: candidate pairs do not depend on the thread count", "[dem]") {
  std::vector<Vec3> x;
  std::vector<Real> r;
  random_spheres(3000, 5.0, 0.1, 3, x, r);
  const CandidatePairs one = find_candidate_pairs(x, r, 0.001, 1);
  const CandidatePairs two = find_candidate_pairs(x, r, 0.001, 2);
  const CandidatePairs three = find_candidate_pairs(x, r, 0.001, 3);
  CHECK(one.first == two.first);
  CHECK(one.second == two.second);
  CHECK(one.second == three.second);
}

TEST_CASE("dem: a rebuild keeps the tangential history of the pairs that remain", "[dem]") {
  CandidatePairs a;
  a.first = {0, 0, 1};
  a.second = {1, 2, 2};
  PairContacts c;
  c.reset(a, 3);
  c.shear[1] = Vec3(1, 2, 3);
  c.overlap[1] = 1e-6;
  c.shear[2] = Vec3(4, 5, 6);
  c.overlap[2] = 2e-6;
  CandidatePairs b;
  b.first = {0, 1, 2};
  b.second = {2, 2, 3};
  c.reset(b, 4);
  REQUIRE(c.size() == 3);
  CHECK(c.shear[0] == Vec3(1, 2, 3));
  CHECK(c.overlap[0] == 1e-6);
  CHECK(c.shear[1] == Vec3(4, 5, 6));
  CHECK(c.shear[2] == Vec3::Zero());
  CHECK(c.overlap[2] < 0.0);
  // Gather index: particle 2 is `second` of slots 0 and 1, `first` of slot 2.
  CHECK(c.first_start[2] == 2);
  CHECK(c.first_start[3] == 3);
  CHECK(c.second_start[3] - c.second_start[2] == 2);
}
