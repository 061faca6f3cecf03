#include "core/error.hpp"
#include "particles/loose_cloud.hpp"
#include "triangulation/triangulate.hpp"

#include <catch2/catch.hpp>

using namespace p2f;
using namespace p2f::triangulation;

namespace {

particles::Packing cubic_lattice(int n, double spacing, double r) {
  particles::Packing p;
  p.box = Box{Vec3::Zero(), Vec3::Constant(n * spacing)};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) p.spheres.add(spacing * Vec3(i + 0.5, j + 0.5, k + 0.5), r);
  return p;
}

}  // namespace

TEST_CASE("triangulation: a random cloud gives a valid mesh with every sphere a vertex",
          "[triangulation]") {
  particles::PsdParams psd;
  psd.kind = particles::PsdKind::bidisperse;
  particles::LooseCloudParams cloud;
  cloud.n = 800;
  const auto packing = particles::make_loose_cloud(psd, cloud);
  const PoreMesh mesh = triangulate(packing);
  CHECK(mesh.check_invariants(packing.spheres.n()).empty());
  CHECK(mesh.hidden_spheres.empty());  // no overlaps: no sphere can be hidden
  CHECK(mesh.n_sphere_vertices == 800);
  // Euler-type count for a 3-D Delaunay mesh: about 6.5 cells per vertex.
  CHECK(mesh.n_cells() > 4 * 800);
  std::size_t boundary = 0;
  for (std::size_t k = 0; k < mesh.n_cells(); ++k) {
    CHECK(mesh.n_wall_vertices(static_cast<CellIndex>(k)) <= 3);
    boundary += mesh.cell_walls[k] != 0 ? 1 : 0;
  }
  CHECK(boundary > 0);
}

TEST_CASE("triangulation: a sphere inside another is hidden and reported", "[triangulation]") {
  particles::Packing p;
  p.box = Box{Vec3::Zero(), Vec3::Constant(4.0)};
  p.spheres.add(Vec3(1, 1, 1), 0.8);
  p.spheres.add(Vec3(1.1, 1, 1), 0.2);  // inside the first
  p.spheres.add(Vec3(3, 3, 3), 0.5);
  const PoreMesh mesh = triangulate(p);
  REQUIRE(mesh.hidden_spheres.size() == 1);
  CHECK(mesh.hidden_spheres[0] == 1);
  CHECK(mesh.check_invariants(3).empty());
}

TEST_CASE("triangulation: degenerate inputs give valid meshes", "[triangulation]") {
  SECTION("simple cubic lattice (co-spherical points)") {
    const auto p = cubic_lattice(4, 1.0, 0.5);
    const PoreMesh mesh = triangulate(p);
    CHECK(mesh.check_invariants(p.spheres.n()).empty());
    CHECK(mesh.hidden_spheres.empty());
  }
  SECTION("one to four spheres") {
    for (int n = 1; n <= 4; ++n) {
      particles::Packing p;
      p.box = Box{Vec3::Zero(), Vec3::Constant(2.0)};
      for (int i = 0; i < n; ++i) p.spheres.add(Vec3(0.3 + 0.4 * i, 0.5 + 0.2 * i, 1.0), 0.1);
      const PoreMesh mesh = triangulate(p);
      CHECK(mesh.check_invariants(p.spheres.n()).empty());
      CHECK(mesh.n_sphere_vertices == n);
    }
  }
  SECTION("all spheres in a plane") {
    particles::Packing p;
    p.box = Box{Vec3::Zero(), Vec3(3, 3, 1)};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) p.spheres.add(Vec3(0.5 + i, 0.5 + j, 0.5), 0.5);
    const PoreMesh mesh = triangulate(p);
    CHECK(mesh.check_invariants(p.spheres.n()).empty());
  }
  SECTION("coincident centres") {
    particles::Packing p;
    p.box = Box{Vec3::Zero(), Vec3::Constant(2.0)};
    p.spheres.add(Vec3(1, 1, 1), 0.3);
    p.spheres.add(Vec3(1, 1, 1), 0.3);
    const PoreMesh mesh = triangulate(p);
    CHECK(mesh.check_invariants(2).empty());
    CHECK(mesh.hidden_spheres.size() == 1);
  }
}

TEST_CASE("triangulation: bad input is an input error naming the problem", "[triangulation]") {
  particles::Packing p;
  p.box = Box{Vec3::Zero(), Vec3::Constant(1.0)};
  CHECK_THROWS_WITH(triangulate(p), Catch::Contains("no sphere"));
  p.spheres.add(Vec3(2, 0.5, 0.5), 0.1);
  CHECK_THROWS_AS(triangulate(p), InputError);
  CHECK_THROWS_WITH(triangulate(p), Catch::Contains("sphere 0") && Catch::Contains("outside the box"));
  p.spheres.position[0] = Vec3(0.5, 0.5, 0.5);
  p.spheres.radius[0] = -1;
  CHECK_THROWS_WITH(triangulate(p), Catch::Contains("radius <= 0"));
  p.spheres.radius[0] = 0.1;
  p.box.hi.x() = 0.0;
  CHECK_THROWS_WITH(triangulate(p), Catch::Contains("invalid box"));
}
