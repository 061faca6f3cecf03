#include "particles/particle_set.hpp"

#include <algorithm>
#include <cassert>
#include <unordered_set>

namespace p2f::particles {

namespace {

template <class T>
void apply_permutation(std::vector<T>& v, std::span<const std::size_t> order) {
  std::vector<T> out;
  out.reserve(order.size());
  for (std::size_t k : order) out.push_back(v[k]);
  v.swap(out);
}

}  // namespace

std::size_t ParticleSet::add(const Vec3& p, Real r, Real density, ParticleId new_id) {
  const ParticleId pid = new_id >= 0 ? new_id : next_id_;
  next_id_ = std::max(next_id_, pid + 1);
  id.push_back(pid);
  position.push_back(p);
  velocity.push_back(Vec3::Zero());
  angular_velocity.push_back(Vec3::Zero());
  force.push_back(Vec3::Zero());
  torque.push_back(Vec3::Zero());
  external_force.push_back(Vec3::Zero());
  radius.push_back(r);
  const Real m = density * sphere_volume(r);
  mass.push_back(m);
  inertia.push_back(0.4 * m * r * r);
  return id.size() - 1;
}

void ParticleSet::resize(std::size_t count) {
  const std::size_t old = n();
  id.resize(count);
  for (std::size_t i = old; i < count; ++i) id[i] = next_id_++;
  position.resize(count, Vec3::Zero());
  velocity.resize(count, Vec3::Zero());
  angular_velocity.resize(count, Vec3::Zero());
  force.resize(count, Vec3::Zero());
  torque.resize(count, Vec3::Zero());
  external_force.resize(count, Vec3::Zero());
  radius.resize(count, 0.0);
  mass.resize(count, 0.0);
  inertia.resize(count, 0.0);
}

void ParticleSet::permute(std::span<const std::size_t> order) {
  assert(order.size() == n());
  apply_permutation(id, order);
  apply_permutation(position, order);
  apply_permutation(velocity, order);
  apply_permutation(angular_velocity, order);
  apply_permutation(force, order);
  apply_permutation(torque, order);
  apply_permutation(external_force, order);
  apply_permutation(radius, order);
  apply_permutation(mass, order);
  apply_permutation(inertia, order);
}

void ParticleSet::set_density(Real density) {
  for (std::size_t i = 0; i < n(); ++i) {
    mass[i] = density * sphere_volume(radius[i]);
    inertia[i] = 0.4 * mass[i] * radius[i] * radius[i];
  }
}

void ParticleSet::set_next_id(ParticleId next) {
  assert(std::all_of(id.begin(), id.end(), [next](ParticleId k) { return k < next; }));
  next_id_ = next;
}

std::ptrdiff_t ParticleSet::find(ParticleId pid) const {
  const auto it = std::find(id.begin(), id.end(), pid);
  return it == id.end() ? -1 : it - id.begin();
}

bool ParticleSet::check_invariants() const {
  const std::size_t k = n();
  if (position.size() != k || velocity.size() != k || angular_velocity.size() != k ||
      force.size() != k || torque.size() != k || external_force.size() != k ||
      radius.size() != k || mass.size() != k || inertia.size() != k)
    return false;
  std::unordered_set<ParticleId> seen(id.begin(), id.end());
  return seen.size() == k;
}

}  // namespace p2f::particles
