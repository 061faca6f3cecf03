#include "dem/contacts.hpp"

#include <algorithm>

namespace p2f::dem {
namespace {

/// Start offsets (size n + 1) of the keys' groups once sorted by key (counting; the keys
/// themselves may be in any order).
std::vector<Index> key_offsets(const std::vector<Index>& keys, std::size_t n) {
  std::vector<Index> start(n + 1, 0);
  for (Index k : keys) ++start[static_cast<std::size_t>(k) + 1];
  for (std::size_t p = 1; p <= n; ++p) start[p] += start[p - 1];
  return start;
}

}  // namespace

void PairContacts::reset(const CandidatePairs& pairs, std::size_t n_particles) {
  const std::size_t m = pairs.size();
  std::vector<Vec3> new_shear(m, Vec3::Zero()), new_normal(m, Vec3::Zero());
  std::vector<Real> new_overlap(m, -1.0), new_stiffness(m, 0.0);
  // Both lists are sorted by (first, second): one merge carries the history over.
  std::size_t o = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const auto key = std::pair(pairs.first[k], pairs.second[k]);
    while (o < size() && std::pair(first[o], second[o]) < key) ++o;
    if (o < size() && std::pair(first[o], second[o]) == key) {
      new_shear[k] = shear[o];
      new_normal[k] = normal[o];
      new_overlap[k] = overlap[o];
      new_stiffness[k] = stiffness[o];
    }
  }
  first = pairs.first;
  second = pairs.second;
  shear = std::move(new_shear);
  normal = std::move(new_normal);
  overlap = std::move(new_overlap);
  stiffness = std::move(new_stiffness);
  force.assign(m, Vec3::Zero());
  moment.assign(m, Vec3::Zero());
  first_start = key_offsets(first, n_particles);
  // Slots by second particle, in increasing slot order within each particle.
  second_start = key_offsets(second, n_particles);
  by_second.resize(m);
  std::vector<Index> fill(second_start.begin(), second_start.end() - 1);
  for (std::size_t k = 0; k < m; ++k)
    by_second[static_cast<std::size_t>(fill[static_cast<std::size_t>(second[k])]++)] = static_cast<Index>(k);
}

void WallContacts::reset(const std::vector<Index>& new_particle, const std::vector<int>& new_wall,
                         std::size_t n_particles) {
  const std::size_t m = new_particle.size();
  std::vector<Vec3> new_shear(m, Vec3::Zero());
  std::vector<Real> new_overlap(m, -1.0), new_stiffness(m, 0.0);
  std::size_t o = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const auto key = std::pair(new_particle[k], new_wall[k]);
    while (o < size() && std::pair(particle[o], wall[o]) < key) ++o;
    if (o < size() && std::pair(particle[o], wall[o]) == key) {
      new_shear[k] = shear[o];
      new_overlap[k] = overlap[o];
      new_stiffness[k] = stiffness[o];
    }
  }
  particle = new_particle;
  wall = new_wall;
  shear = std::move(new_shear);
  overlap = std::move(new_overlap);
  stiffness = std::move(new_stiffness);
  force.assign(m, Vec3::Zero());
  moment.assign(m, Vec3::Zero());
  particle_start = key_offsets(particle, n_particles);
}

}  // namespace p2f::dem
