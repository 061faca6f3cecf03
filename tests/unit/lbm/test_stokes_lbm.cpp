// The lattice-Boltzmann reference against exact Stokes results: plane Poiseuille flow (exact
// on the lattice for TRT with Lambda = 3/16 and half-way bounce-back), independence of the
// lattice viscosity, the mirror faces against the periodic cell they must reproduce, simple
// cubic arrays against Zick & Homsy (1982).
#include "lbm_cases.hpp"

#include "core/error.hpp"
#include "lbm/permeability.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace p2f;
using namespace p2f::lbm;

namespace {

VoxelGrid empty_grid(std::int64_t nx, std::int64_t ny, std::int64_t nz) {
  VoxelGrid g;
  g.n = {nx, ny, nz};
  g.h = 1;
  g.solid.assign(static_cast<std::size_t>(nx * ny * nz), 0);
  return g;
}

}  // namespace

TEST_CASE("lbm: plane Poiseuille flow between no-slip walls is exact on the nodes", "[lbm]") {
  // Walls at the box faces x = 0 and x = H (half-way bounce-back), y periodic, flow along z
  // between two pressure faces. TRT with Lambda = 3/16 gives the parabola u = G x (H - x) / 2 nu
  // exactly at the nodes x = 1/2, 3/2, ... at any H; their mean is G (H^2 / 12 + 1 / 24) / nu
  // (the midpoint rule on the parabola), so K = H^2 / 12 + 1 / 24 in node spacings.
  for (std::int64_t H : {4, 7}) {
    const VoxelGrid g = empty_grid(H, 2, 6);
    StokesParams p;
    p.faces = {Face::no_slip, Face::periodic, Face::flow};
    p.tolerance = 1e-12;
    for (double tau : {0.7, 2.0}) {
      p.tau = tau;
      const StokesResult r = solve_stokes(g, p);
      INFO("H " << H << " tau " << tau << " iterations " << r.iterations);
      REQUIRE(r.converged);
      // 1e-9: the stopping rule stops at a relative change below 1e-12 per check.
      CHECK(r.K == Approx(static_cast<double>(H * H) / 12.0 + 1.0 / 24.0).epsilon(1e-9));
      CHECK(r.flux_balance < 1e-12);
    }
  }
}

TEST_CASE("lbm: K does not depend on the lattice viscosity", "[lbm]") {
  // The touching sc array: the steady TRT solution depends on Lambda only, so tau 0.6, 1 and
  // 3 must give one K to the convergence tolerance (1e-9 per check; 1e-7 allows the residual).
  const VoxelGrid g = test::sc_grid(0.5236, 12);
  StokesParams p;
  p.faces = {Face::periodic, Face::periodic, Face::periodic};
  p.tolerance = 1e-10;
  double K_ref = 0;
  for (double tau : {1.0, 0.6, 3.0}) {
    p.tau = tau;
    const StokesResult r = solve_stokes(g, p);
    REQUIRE(r.converged);
    if (K_ref == 0) K_ref = r.K;
    INFO("tau " << tau);
    CHECK(r.K == Approx(K_ref).epsilon(1e-7));
  }
}

TEST_CASE("lbm: slip and pressure faces give the periodic cell's K on a symmetric cell", "[lbm]") {
  // A sphere at the centre of the cell: the faces are planes of symmetry of the periodic array,
  // so mirror faces (slip laterally, antisymmetric pressure faces along the flow) must give the
  // periodic K. The touching case has solid nodes on every face.
  for (double c : {0.125, 0.5236}) {
    const VoxelGrid g = test::sc_grid(c, 12);
    StokesParams p;
    p.tolerance = 1e-10;
    p.faces = {Face::periodic, Face::periodic, Face::periodic};
    const StokesResult periodic = solve_stokes(g, p);
    p.faces = {Face::slip, Face::slip, Face::flow};
    const StokesResult walled = solve_stokes(g, p);
    INFO("c " << c);
    REQUIRE(periodic.converged);
    REQUIRE(walled.converged);
    CHECK(walled.K == Approx(periodic.K).epsilon(1e-7));
    CHECK(walled.flux_balance < 1e-4);
  }
}

TEST_CASE("lbm: no-slip lateral walls lower K below slip walls", "[lbm]") {
  const VoxelGrid g = test::sc_grid(0.125, 12);
  StokesParams p;
  p.tolerance = 1e-8;
  p.faces = {Face::slip, Face::slip, Face::flow};
  const StokesResult slip = solve_stokes(g, p);
  p.faces = {Face::no_slip, Face::no_slip, Face::flow};
  const StokesResult no_slip = solve_stokes(g, p);
  REQUIRE(slip.converged);
  REQUIRE(no_slip.converged);
  // One cell between two no-slip walls: well below the slip (periodic array) value.
  CHECK(no_slip.K < 0.8 * slip.K);
}

TEST_CASE("lbm: simple cubic arrays against Zick & Homsy", "[lbm][slow]") {
  // 48 nodes per cell edge, the mean over 2 sub-node positions of the sphere (a single
  // sphere's staircase depends on where it falls). The tolerance: the first-order bias of the
  // bounce-back staircase at this resolution, measured at -1.4 to -2.7 % over the seven solid
  // fractions (mean of 4 positions; docs/lbm.md); 3 %.
  for (double c : {0.125, 0.5236}) {
    double zh = 0;
    for (const auto& z : test::zick_homsy_sc())
      if (std::abs(z.c - c) < 1e-9) zh = z.K_over_a2();
    REQUIRE(zh > 0);  // the fraction is in data/zick_homsy_1982_sc.csv
    double sum = 0;
    for (int o = 0; o < 2; ++o) {
      auto cell = test::sc_cell(c);
      cell.spheres.position[0] += Vec3::Constant(0.25 * o / 48.0);
      VoxelGrid g = make_grid(cell, 2 * cell.spheres.radius[0] * 48, 1 << 30);
      voxelise(cell, {true, true, true}, g);
      StokesParams p;
      p.faces = {Face::periodic, Face::periodic, Face::periodic};
      p.tau = 3;
      p.tolerance = 1e-8;
      const StokesResult r = solve_stokes(g, p);
      REQUIRE(r.converged);
      const double a = cell.spheres.radius[0];
      sum += r.K * g.h * g.h / (a * a);
    }
    INFO("c " << c << " LBM K/a^2 " << sum / 2 << " Zick & Homsy " << zh);
    CHECK(sum / 2 == Approx(zh).epsilon(0.03));
  }
}

TEST_CASE("lbm: a one-node gap across the flow does not keep the flux from converging", "[lbm]") {
  // A fluid node between two solid layers normal to the force exchanges that momentum with
  // the walls only, and keeps an undamped orbit about its steady value (a start from f = t
  // leaves j oscillating by the force for ever); without the 4-step means and the start at
  // rest the stopping rule would never be met.
  VoxelGrid g = empty_grid(4, 4, 8);
  for (std::int64_t i = 0; i < 4; ++i)
    for (std::int64_t j = 0; j < 4; ++j) {
      g.solid[static_cast<std::size_t>(g.index(i, j, 3))] = 1;
      g.solid[static_cast<std::size_t>(g.index(i, j, 5))] = 1;
    }
  g.solid[static_cast<std::size_t>(g.index(1, 1, 3))] = 0;  // a hole through both layers ...
  g.solid[static_cast<std::size_t>(g.index(1, 2, 5))] = 0;  // ... offset: flow crosses the gap sideways
  StokesParams p;
  // Slip sides: the gap's nodes beside the mirror faces orbit with period 4 about their steady
  // value; the fluxes are 4-step means (stokes_solver.hpp), so the stopping rule is still met.
  p.tolerance = 1e-9;
  for (Face side : {Face::periodic, Face::slip}) {
    p.faces = {side, side, Face::flow};
    const StokesResult r = solve_stokes(g, p);
    CHECK(r.converged);
    CHECK(r.K > 0);
  }
}

TEST_CASE("lbm: closed pockets are found and filled", "[lbm]") {
  VoxelGrid g = empty_grid(5, 5, 5);
  // A solid shell around the node (2, 2, 2) in the 18 link directions.
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const int m = std::abs(dx) + std::abs(dy) + std::abs(dz);
        if (m == 1 || m == 2) g.solid[static_cast<std::size_t>(g.index(2 + dx, 2 + dy, 2 + dz))] = 1;
      }
  // Linked only through body diagonals, which D3Q19 does not have: a pocket.
  CHECK(fill_dead_pockets(g, 2, {false, false, false}) == 1);
  CHECK(g.solid[static_cast<std::size_t>(g.index(2, 2, 2))] == 1);
  CHECK(fill_dead_pockets(g, 2, {false, false, false}) == 0);
}

TEST_CASE("lbm: voxelisation marks exactly the nodes whose centre is inside a sphere", "[lbm]") {
  particles::Packing p;
  p.box.hi = Vec3(1, 1, 1);
  p.spheres.add(Vec3(0.5, 0.5, 0.5), 0.3);
  p.spheres.add(Vec3(0.95, 0.5, 0.5), 0.1);  // crosses the face x = 1
  VoxelGrid g = make_grid(p, 20, 1 << 20);  // h = 0.2 / 20 = 0.01: 100 nodes per edge
  REQUIRE(g.n[0] == 100);
  for (bool periodic : {false, true}) {
    voxelise(p, {periodic, periodic, periodic}, g);
    std::int64_t mismatches = 0;
    for (std::int64_t k = 0; k < g.n[2]; ++k)
      for (std::int64_t j = 0; j < g.n[1]; ++j)
        for (std::int64_t i = 0; i < g.n[0]; ++i) {
          const Vec3 x = g.origin + g.h * Vec3(i + 0.5, j + 0.5, k + 0.5);
          bool inside = false;
          for (std::size_t s = 0; s < p.spheres.n(); ++s)
            for (double shift : {0.0, 1.0, -1.0}) {
              if (!periodic && shift != 0) continue;
              const Vec3 c = p.spheres.position[s] + Vec3(shift, 0, 0);
              if ((x - c).squaredNorm() <= p.spheres.radius[s] * p.spheres.radius[s]) inside = true;
            }
          if (inside != (g.solid[static_cast<std::size_t>(g.index(i, j, k))] == 1)) ++mismatches;
        }
    INFO("periodic " << periodic);
    CHECK(mismatches == 0);
  }
}

TEST_CASE("lbm: bad resolutions and oversized lattices are refused with the option named", "[lbm]") {
  const auto p = test::sc_cell(0.1);
  CHECK_THROWS_WITH(make_grid(p, 1, 1 << 20), Catch::Contains("--resolution") && Catch::Contains("at least 2"));
  CHECK_THROWS_WITH(make_grid(p, 400, 1000), Catch::Contains("lattice nodes") && Catch::Contains("lower the resolution"));
}

TEST_CASE("lbm: the permeameter reports K in m^2 consistent with the lattice", "[lbm]") {
  // The sc cell scaled to 2 mm: K scales with the square of the size, Q with K.
  auto cell = test::sc_cell(0.216);
  const double s = 2e-3;
  cell.box.hi *= s;
  cell.spheres.position[0] *= s;
  cell.spheres.radius[0] *= s;
  pfv::FlowParams flow;
  flow.viscosity = 1e-3;
  pfv::PermeameterParams perm;
  perm.axes = {0, 2};
  perm.pressure_drop = 10;
  LbmOptions o;
  o.resolution = 12;
  o.tolerance = 1e-9;
  const auto r = measure_permeability_lbm(cell, flow, perm, o);
  REQUIRE(r.axes.size() == 2);
  const double a = cell.spheres.radius[0];
  for (const auto& x : r.axes) {
    INFO("axis " << x.axis);
    CHECK(x.solve.converged);
    CHECK(x.K == Approx(x.solve.K * r.grid.h * r.grid.h).epsilon(1e-12));
    // Q = K S dp / (mu L) on the 2 mm cube.
    CHECK(x.inflow == Approx(x.K * s * s * 10 / (1e-3 * s)).epsilon(1e-4));
    CHECK(x.outflow == Approx(-x.inflow).epsilon(1e-4));
    CHECK(x.K / (a * a) == Approx(0.1382).epsilon(0.15));  // coarse: 12 nodes per diameter
  }
  // Cubic symmetry: the same K along x and z.
  CHECK(r.axes[0].K == Approx(r.axes[1].K).epsilon(1e-6));
}

TEST_CASE("lbm: the lattice covers the box: exactly on a cube, within h/2 otherwise", "[lbm]") {
  // A lattice face inside or beyond a wall removes or adds the wall's fluid layer (docs/lbm.md).
  particles::Packing p;
  p.box.hi = Vec3(7.15e-3, 7.15e-3, 7.15e-3);
  p.spheres.add(Vec3(3e-3, 3e-3, 3e-3), 0.5e-3);
  for (double R : {6.0, 9.0, 12.0}) {
    const VoxelGrid g = make_grid(p, R, 1 << 24);
    INFO("R " << R);
    CHECK(g.box_mismatch(p.box) < 1e-12);
    CHECK(std::abs(g.h - 1e-3 / R) < 0.5 * g.h / static_cast<double>(g.n[0]) + 1e-15);
    CHECK(std::abs(g.origin[0]) < 1e-15);
  }
  p.box.hi = Vec3(7.15e-3, 7.15e-3, 9.4e-3);
  const VoxelGrid g = make_grid(p, 9, 1 << 24);
  for (int a = 0; a < 3; ++a) CHECK(std::abs(static_cast<double>(g.n[a]) * g.h - p.box.size()[a]) <= 0.5 * g.h);
}
