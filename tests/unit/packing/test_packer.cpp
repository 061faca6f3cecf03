// The growth-and-lubrication packer (docs/model.md section 2) on 300-2000 spheres.
#include "packing/packer.hpp"
#include "particles/loose_cloud.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include <fmt/format.h>

using namespace p2f;
using Catch::Detail::Approx;

namespace {

particles::Packing cloud(std::int64_t n, Real fine_mass_ratio, std::uint64_t seed = 1) {
  particles::PsdParams psd;
  if (fine_mass_ratio >= 0.0) {
    psd.kind = particles::PsdKind::bidisperse;
    psd.fine_mass_ratio = fine_mass_ratio;
  }
  particles::LooseCloudParams c;
  c.n = n;
  c.seed = seed;
  return particles::make_loose_cloud(psd, c);
}

packing::PackResult run(const particles::Packing& c, Real target, int threads = 0) {
  packing::PackParams p;
  p.target_porosity = target;
  dem::DemParams d;
  d.threads = threads;
  return packing::pack(c, particles::Material{}, d, p);
}

/// Mass fraction of spheres below the geometric mean of the extreme diameters (the fine class).
Real fine_fraction(const particles::ParticleSet& s) {
  const auto [lo, hi] = std::minmax_element(s.radius.begin(), s.radius.end());
  const Real cut = std::sqrt(*lo * *hi);
  Real fine = 0.0, total = 0.0;
  for (Real r : s.radius) {
    const Real m = r * r * r;
    total += m;
    if (r < cut) fine += m;
  }
  return fine / total;
}

}  // namespace

TEST_CASE("pack: a monodisperse packing reaches its target porosity, stable and barely overlapping", "[pack][slow]") {
  const particles::Packing c = cloud(1000, -1.0);
  const packing::PackResult r = run(c, 0.43);
  INFO(r.status.message);
  REQUIRE(r.status.ok());
  const Real n = particles::porosity(r.packing);
  // 0.002: the tolerance (the packer stops lubricating at target + 0.001).
  CHECK(n == Approx(0.43).margin(0.002));
  CHECK(r.final_measures.porosity == Approx(n).margin(1e-9));  // scaling back changes nothing
  CHECK(r.final_measures.unbalanced_force < 0.01);
  CHECK(r.final_measures.mean_stress == Approx(1e4).epsilon(0.01));
  // sigma / E = 1e-3: the largest overlap stays below 5 % of the radius.
  CHECK(r.final_measures.max_overlap_ratio < 0.05);
  // Back at the PSD's scale.
  CHECK(r.packing.spheres.radius[0] == Approx(0.5e-3).epsilon(1e-12));
  CHECK(r.packing.target_porosity == 0.43);
  REQUIRE(r.history.at("porosity").size() > 10);
  CHECK(r.history.at("porosity").front() == Approx(0.7).margin(1e-6));  // the cloud, step 0
  CHECK(r.history.at("friction").back() == Approx(std::tan(particles::Material{}.friction_angle)));
  CHECK(r.history.at("step").size() == r.history.at("coordination").size());
}

TEST_CASE("pack: the paper's bi-disperse mixture keeps its mass fractions and reaches the porosity", "[pack][slow]") {
  const particles::Packing c = cloud(2000, 0.3);
  const packing::PackResult r = run(c, 0.36);
  INFO(r.status.message);
  REQUIRE(r.status.ok());
  CHECK(particles::porosity(r.packing) == Approx(0.36).margin(0.002));
  // Growth is homothetic: the mass fractions are the cloud's, which are the PSD's to within one
  // coarse sphere (~3 % of the mass at N = 2000, M = 0.3).
  CHECK(fine_fraction(r.packing.spheres) == Approx(fine_fraction(c.spheres)).epsilon(1e-12));
  CHECK(fine_fraction(c.spheres) == Approx(0.3).margin(0.03));
  CHECK(r.final_measures.unbalanced_force < 0.01);
  // A fine sphere between coarse ones carries ~sigma R_c^2 on a stiffness ~E r_f: d / r_f ~
  // (sigma / E) (R_c / r_f)^2 ~ 2.5e-2, a few times more in force chains (docs/dem.md).
  CHECK(r.final_measures.max_overlap_ratio < 0.15);
}

TEST_CASE("pack: the same seed gives the same packing, whatever the thread count", "[pack][slow]") {
  const packing::PackResult a = run(cloud(300, -1.0, 9), 0.45, 1);
  const packing::PackResult b = run(cloud(300, -1.0, 9), 0.45, 2);
  REQUIRE(a.status.ok());
  REQUIRE(a.packing.spheres.n() == b.packing.spheres.n());
  CHECK(a.steps == b.steps);
  CHECK(a.packing.spheres.position == b.packing.spheres.position);
  CHECK(a.packing.spheres.radius == b.packing.spheres.radius);
  const packing::PackResult other = run(cloud(300, -1.0, 10), 0.45, 1);
  CHECK(other.packing.spheres.position != a.packing.spheres.position);
}

TEST_CASE("pack: the history holds each step once, the final one included", "[pack][slow]") {
  // The packer measures every 50 steps, so with a history row every 50 steps the last step is
  // always a history step: the final state must not be recorded a second time (found when a
  // -march=native build's trajectory ended on a multiple of 100 in the back-off test below).
  packing::PackParams p;
  p.target_porosity = 0.45;
  p.history_interval = 50;
  const packing::PackResult r = packing::pack(cloud(300, -1.0, 9), particles::Material{}, dem::DemParams{}, p);
  REQUIRE(r.status.ok());
  const std::vector<double>& steps = r.history.at("step");
  REQUIRE(steps.size() >= 2);
  CHECK(std::adjacent_find(steps.begin(), steps.end(), std::greater_equal<double>()) == steps.end());
  CHECK(steps.back() == Approx(static_cast<double>(r.steps)));
  for (const auto& [name, column] : r.history) CHECK(column.size() == steps.size());
}

TEST_CASE("pack: an unreachable porosity stops with friction zero and says what was reached", "[pack][slow]") {
  const packing::PackResult r = run(cloud(400, -1.0), 0.25);
  CHECK(r.status.code == StatusCode::not_converged);
  CHECK_THAT(r.status.message, Catch::Contains("unreachable") && Catch::Contains("0.25"));
  CHECK(r.friction_angle == 0.0);
  const Real reached = particles::porosity(r.packing);
  CHECK(reached > 0.3);
  CHECK(reached < 0.45);
  CHECK(r.final_measures.unbalanced_force < 0.01);
}

TEST_CASE("pack: a sphere crushed during growth sends growth back at half the rate", "[pack][slow]") {
  // At 50 kPa (sigma / E = 5e-3) the early growth is 1 % of the radius per update: by step 80 a
  // fine sphere is squeezed to more than half its radius between two coarse ones (the DEM's
  // overlap limit). Without the back-off the packing stops there as unstable.
  const particles::Packing c = cloud(2000, 0.5);
  packing::PackParams p;
  p.target_porosity = 0.335;  // growth ends at 0.342: the test is about growth
  p.target_stress = 5e4;
  const packing::PackResult r = packing::pack(c, particles::Material{}, dem::DemParams{}, p);
  INFO(r.status.message);
  REQUIRE(r.status.ok());
  CHECK(r.growth_backoffs >= 1);
  CHECK(r.growth_backoffs <= 4);
  CHECK(r.steps_discarded > 0);  // the attempts gone back from
  CHECK(r.final_measures.mean_stress == Approx(5e4).epsilon(0.01));
  // Overlaps scale with sigma / E: 5 x the 10 kPa test's, below the DEM's limit of 0.5.
  CHECK(r.final_measures.max_overlap_ratio < 0.5);
  WARN("growth back-offs: " << r.growth_backoffs);
  // The history is one trajectory: the rows of the abandoned attempt are gone.
  const std::vector<double>& steps = r.history.at("step");
  CHECK(std::adjacent_find(steps.begin(), steps.end(), std::greater_equal<double>()) == steps.end());
  CHECK(steps.back() == Approx(static_cast<double>(r.steps)));
}

TEST_CASE("pack: parameters out of range are input errors naming the key", "[pack]") {
  packing::PackParams p;
  p.friction_factor = 1.0;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("pack.friction_factor = 1") && Catch::Contains("(0, 1)"));
  p = {};
  p.target_porosity = 0.0;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("pack.target_porosity"));
}

TEST_CASE("pack: a friction step that compacts past the target is undone and the friction bisected", "[pack][slow]") {
  // Coarse friction steps make the porosity jump past the target; without going back the
  // packing would keep that porosity. At least one of these runs must go back. (A packing that
  // keeps compacting at a fixed friction is not helped by this: the bisections then run out and
  // the last one is accepted.)
  int bisected = 0;
  for (Real factor : {0.5, 0.3}) {
    packing::PackParams p;
    p.target_porosity = 0.42;
    p.friction_factor = factor;
    dem::DemParams d;
    d.threads = 1;
    const packing::PackResult r = packing::pack(cloud(1000, -1.0), particles::Material{}, d, p);
    INFO("friction factor " << factor << ": " << r.status.message);
    REQUIRE(r.status.ok());
    bisected += r.friction_bisections > 0;
    // Every step undone is counted (the report's work and rate include them), and only those.
    const bool went_back = r.friction_bisections > 0 || r.growth_backoffs > 0 || r.first_growth_porosity >= 0;
    CHECK((r.steps_discarded > 0) == went_back);
    CHECK(particles::porosity(r.packing) == Approx(p.target_porosity).margin(0.002));
    // The history goes back with the packer: its steps stay increasing.
    const std::vector<double>& steps = r.history.at("step");
    CHECK(std::is_sorted(steps.begin(), steps.end()));
    CHECK(std::adjacent_find(steps.begin(), steps.end()) == steps.end());
  }
  CHECK(bisected > 0);
}

TEST_CASE("pack: targets from the densest to the loosest of the paper's mixture are met or refused with what is reachable",
          "[pack][slow]") {
  // The main job's sample (3000 spheres, M = 0.3, 10 kPa): growth at the material's 30 deg
  // ends at porosity ~0.347, frictionless lubrication goes below 0.28, growth at 60 deg ends
  // at ~0.36-0.37. Every target is either met within pack.porosity_tolerance (0.002, the
  // packer's own acceptance) or refused, with the packing written and the reason named.
  const particles::Packing c = cloud(3000, 0.3);
  const Real tol = packing::PackParams{}.porosity_tolerance;
  int met = 0, met_looser_than_growth = 0, refused_dense = 0, refused_loose = 0;
  Real first_growth = -1.0;
  for (Real target : {0.22, 0.28, 0.32, 0.34, 0.355, 0.362, 0.365, 0.38}) {
    dem::DemParams d;
    d.threads = 1;
    packing::PackParams p;
    p.target_porosity = target;
    const packing::PackResult r = packing::pack(c, particles::Material{}, d, p);
    const Real n = particles::porosity(r.packing);
    INFO("target " << target << ": porosity " << n << ", " << r.status.message);
    CHECK(r.final_measures.unbalanced_force < 0.01);  // whatever the outcome, a stable packing
    if (r.first_growth_porosity >= 0.0) first_growth = r.first_growth_porosity;
    if (r.status.ok()) {
      CHECK(n == Approx(target).margin(tol));
      ++met;
      if (r.first_growth_porosity >= 0.0) {
        // Looser than growth at the material's friction: the packer grew again at 60 deg.
        CHECK(r.growth_friction_angle == Approx(std::numbers::pi / 3));
        CHECK(r.first_growth_porosity < target);
        ++met_looser_than_growth;
      }
      continue;
    }
    REQUIRE(r.status.code == StatusCode::not_converged);
    CHECK_THAT(r.status.message, Catch::Contains(fmt::format("{}", target)));
    if (r.status.message.find("is unreachable") != std::string::npos) {
      CHECK(n > target + tol);  // denser than frictionless is not reached: n is what was
      CHECK(r.friction_angle == 0.0);
      ++refused_dense;
    } else if (r.status.message.find("looser than growth reaches") != std::string::npos) {
      CHECK(n < target - tol);
      CHECK_THAT(r.status.message, Catch::Contains(fmt::format("<= {:.3f}", std::floor(1000.0 * n) / 1000.0)));
      ++refused_loose;
    } else {
      // A target inside a collapse of the packing: the message gives the step around it.
      CHECK_THAT(r.status.message, Catch::Contains("falls off a step") && Catch::Contains("outside it"));
    }
  }
  CHECK(refused_dense == 1);  // 0.22
  CHECK(refused_loose == 1);  // 0.38
  CHECK(met >= 4);            // 0.28, 0.32, 0.34 and one above the first growth at least
  CHECK(met_looser_than_growth >= 1);
  CHECK(first_growth == Approx(0.347).margin(0.005));
}
