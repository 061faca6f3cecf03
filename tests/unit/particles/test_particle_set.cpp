#include "particles/particle_set.hpp"

#include <catch2/catch.hpp>

#include <vector>

using namespace p2f;
using namespace p2f::particles;

TEST_CASE("particles: add derives mass and inertia from radius and density", "[particles]") {
  ParticleSet s;
  const auto i = s.add(Vec3(1, 2, 3), 0.5, 2500.0);
  CHECK(s.n() == 1);
  CHECK(s.mass[i] == Approx(2500.0 * 4.0 / 3.0 * 3.14159265358979323846 * 0.125));
  CHECK(s.inertia[i] == Approx(0.4 * s.mass[i] * 0.25));
  CHECK(s.check_invariants());
}

TEST_CASE("particles: permute moves every field together and keeps ids stable", "[particles]") {
  ParticleSet s;
  for (int k = 0; k < 5; ++k) {
    s.add(Vec3(k, 0, 0), 0.1 * (k + 1), 1000.0);
    s.velocity.back() = Vec3(0, k, 0);
  }
  const std::vector<std::size_t> order{4, 2, 0, 1, 3};
  s.permute(order);
  for (std::size_t i = 0; i < s.n(); ++i) {
    const auto old = static_cast<double>(order[i]);
    CHECK(s.id[i] == static_cast<ParticleId>(order[i]));
    CHECK(s.position[i].x() == old);
    CHECK(s.velocity[i].y() == old);
    CHECK(s.radius[i] == Approx(0.1 * (old + 1)));
  }
  CHECK(s.find(4) == 0);
  CHECK(s.find(99) == -1);
  CHECK(s.check_invariants());
}

TEST_CASE("particles: invariants catch arrays out of step and duplicate ids", "[particles]") {
  ParticleSet s;
  s.add(Vec3::Zero(), 1.0);
  s.add(Vec3::Zero(), 1.0);
  s.radius.pop_back();
  CHECK_FALSE(s.check_invariants());
  s.radius.push_back(1.0);
  s.id[1] = s.id[0];
  CHECK_FALSE(s.check_invariants());
}

TEST_CASE("particles: resize zero-fills and assigns fresh ids", "[particles]") {
  ParticleSet s;
  s.add(Vec3::Ones(), 1.0, 0.0, 7);
  s.resize(3);
  CHECK(s.n() == 3);
  CHECK(s.id[1] == 8);
  CHECK(s.id[2] == 9);
  CHECK(s.radius[2] == 0.0);
  CHECK(s.check_invariants());
}

TEST_CASE("particles: set_next_id restores the id that add gives next", "[particles]") {
  ParticleSet s;
  s.add(Vec3::Zero(), 1.0, 1.0, 4);
  CHECK(s.next_id() == 5);
  s.set_next_id(12);
  CHECK(s.next_id() == 12);
  CHECK(s.id[s.add(Vec3::Zero(), 1.0)] == 12);
  CHECK(s.next_id() == 13);
}
