#include "core/error.hpp"
#include "particles/loose_cloud.hpp"
#include "pfv/permeability.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace p2f;
using namespace p2f::pfv;

namespace {

/// Runs the whole permeameter along x and z and checks the promise for degenerate input: a
/// finite, positive K with mass balance, whatever the geometry.
PermeabilityReport check_defined(const particles::Packing& p) {
  PermeameterParams perm;
  perm.axes = {0, 2};
  const PermeabilityReport r = measure_permeability(p, FlowParams{}, perm, linalg::SolverParams{});
  for (const auto& a : r.axes) {
    INFO("axis " << a.axis << ": " << r.geometry_summary);
    CHECK(std::isfinite(a.K));
    CHECK(a.K > 0);
    CHECK(std::isfinite(a.K_star));
    CHECK(a.mass_balance < 1e-9);
  }
  return r;
}

particles::Packing lattice(int n, double spacing, double r) {
  particles::Packing p;
  p.box = Box{Vec3::Zero(), Vec3::Constant(n * spacing)};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) p.spheres.add(spacing * Vec3(i + 0.5, j + 0.5, k + 0.5), r);
  return p;
}

}  // namespace

TEST_CASE("pfv: a simple cubic lattice merges its co-spherical cells and is isotropic", "[pfv]") {
  const auto r = check_defined(lattice(4, 1.0, 0.5));
  // Each cube of 8 touching spheres is one pore, split by the triangulation into tetrahedra
  // with one power centre: they are merged.
  CHECK(r.n_pores < r.n_cells);
  CHECK(r.axes[0].K == Approx(r.axes[1].K).epsilon(1e-9));
}

TEST_CASE("pfv: overlapping and touching spheres give a defined result", "[pfv]") {
  check_defined(lattice(3, 1.0, 0.55));  // overlapping neighbours
  check_defined(lattice(3, 1.0, 0.5));   // touching
}

TEST_CASE("pfv: spheres crossing the walls give a defined result", "[pfv]") {
  particles::Packing p;
  p.box = Box{Vec3::Zero(), Vec3(3, 3, 3)};
  p.spheres.add(Vec3(0.1, 1.5, 1.5), 0.4);  // crosses x_min
  p.spheres.add(Vec3(1.5, 1.5, 2.9), 0.4);  // crosses z_max
  p.spheres.add(Vec3(2.9, 2.9, 0.1), 0.3);  // at a corner
  p.spheres.add(Vec3(1.5, 0.8, 1.0), 0.5);
  p.spheres.add(Vec3(1.2, 2.0, 1.8), 0.45);
  const auto r = check_defined(p);
  // D* uses only the solid inside the box.
  CHECK(r.measures.porosity > 1 - 5 * 0.6 / 27.0);
}

TEST_CASE("pfv: a sphere inside another is hidden, reported and still solid", "[pfv]") {
  particles::Packing p;
  p.box = Box{Vec3::Zero(), Vec3(3, 3, 3)};
  p.spheres.add(Vec3(1.5, 1.5, 1.5), 0.8);
  p.spheres.add(Vec3(1.6, 1.5, 1.5), 0.2);
  p.spheres.add(Vec3(0.6, 0.6, 2.2), 0.4);
  const auto r = check_defined(p);
  CHECK(r.n_hidden_spheres == 1);
}

TEST_CASE("pfv: one to four spheres give a defined result", "[pfv]") {
  for (int n = 1; n <= 4; ++n) {
    particles::Packing p;
    p.box = Box{Vec3::Zero(), Vec3(2, 2, 2)};
    for (int i = 0; i < n; ++i) p.spheres.add(Vec3(0.4 + 0.35 * i, 0.6 + 0.25 * i, 0.5 + 0.3 * i), 0.3);
    check_defined(p);
  }
}

TEST_CASE("pfv: spheres all in one plane give a defined result", "[pfv]") {
  particles::Packing p;
  p.box = Box{Vec3::Zero(), Vec3(3, 3, 2)};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) p.spheres.add(Vec3(0.5 + i, 0.5 + j, 1.0), 0.45);
  check_defined(p);
}

TEST_CASE("pfv: an empty box is an input error, not a crash", "[pfv]") {
  particles::Packing p;
  p.box = Box{Vec3::Zero(), Vec3::Ones()};
  CHECK_THROWS_AS(measure_permeability(p, FlowParams{}, PermeameterParams{}, linalg::SolverParams{}),
                  InputError);
}

TEST_CASE("pfv: a pore sealed by overlapping spheres is found, excluded and reported", "[pfv]") {
  // Four spheres at the corners of a regular tetrahedron of edge a with a / sqrt(3) < R <
  // a sqrt(3/8): every face is covered by the three discs (its farthest point from the
  // corners is at a / sqrt(3)), but the centre (at a sqrt(3/8) from the corners) is void.
  const double a = 1.0, R = 0.595;
  particles::Packing p;
  p.box = Box{Vec3::Constant(-2.0), Vec3::Constant(2.0)};
  const Vec3 c[4] = {Vec3(1, 1, 1), Vec3(1, -1, -1), Vec3(-1, 1, -1), Vec3(-1, -1, 1)};
  for (const Vec3& x : c) p.spheres.add(x * (a / std::sqrt(8.0)), R);
  p.spheres.add(Vec3(1.5, 1.5, -1.5), 0.3);  // something else in the box
  PermeameterParams perm;
  perm.axes = {2};
  const PermeabilityReport r = measure_permeability(p, FlowParams{}, perm, linalg::SolverParams{});
  const auto& f = r.axes[0].flow;
  REQUIRE(f.n_isolated_cells >= 1);
  // The sectors of overlapping spheres overlap too: the model's void volume of the sealed cell
  // is negative, and the geometry says so instead of hiding it.
  CHECK(r.geometry.n_negative_void >= 1);
  CHECK(r.axes[0].mass_balance < 1e-10);
  CHECK(std::isfinite(r.axes[0].K));
}
