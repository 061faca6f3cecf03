#include "dem/measures.hpp"

#include "geometry/measures.hpp"

#include <algorithm>
#include <vector>

namespace p2f::dem {

DemMeasures measure(const DemEngine& engine) {
  const particles::ParticleSet& sp = engine.particles();
  const PairContacts& c = engine.contacts();
  const WallContacts& wc = engine.wall_contacts();
  DemMeasures m;
  m.step = engine.step_count();
  m.time = engine.time();
  m.time_step = engine.time_step();
  m.box = engine.walls().box;
  const std::size_t n = sp.n();
  std::vector<int> contacts_of(n, 0);
  Real contact_force_sum = 0.0;
  Eigen::Matrix3d fabric = Eigen::Matrix3d::Zero();
  for (std::size_t s = 0; s < c.size(); ++s) {
    if (c.overlap[s] <= 0.0) continue;
    const std::size_t i = static_cast<std::size_t>(c.first[s]);
    const std::size_t j = static_cast<std::size_t>(c.second[s]);
    ++m.n_contacts;
    ++contacts_of[i];
    ++contacts_of[j];
    contact_force_sum += c.force[s].norm();
    // Branch vector l = x_j - x_i with the force on j: compressive positive.
    fabric += c.force[s] * engine.cell().minimum_image(sp.position[j] - sp.position[i]).transpose();
    const Real ratio = c.overlap[s] / std::min(sp.radius[i], sp.radius[j]);
    m.max_overlap_ratio = std::max(m.max_overlap_ratio, ratio);
  }
  for (std::size_t s = 0; s < wc.size(); ++s) {
    if (wc.overlap[s] <= 0.0) continue;
    const std::size_t i = static_cast<std::size_t>(wc.particle[s]);
    ++m.n_wall_contacts;
    ++contacts_of[i];
    contact_force_sum += wc.force[s].norm();
    // Lever from the centre to the contact point, with minus the wall's force on the sphere.
    Vec3 lever = Vec3::Zero();
    lever[wall_axis(wc.wall[s])] = wall_sign(wc.wall[s]) * (sp.radius[i] - 0.5 * wc.overlap[s]);
    fabric -= wc.force[s] * lever.transpose();
    m.max_overlap_ratio = std::max(m.max_overlap_ratio, wc.overlap[s] / sp.radius[i]);
  }
  const std::size_t n_touching = m.n_contacts + m.n_wall_contacts;
  Real resultant_sum = 0.0, solid = 0.0;
  // Along a periodic axis a sphere crossing a face counts whole (its outside part comes back
  // through the opposite face): the box is widened by the largest radius there.
  Box solid_box = m.box;
  const Real r_max = *std::max_element(sp.radius.begin(), sp.radius.end());
  for (int a = 0; a < 3; ++a)
    if (engine.cell().periodic(a)) {
      solid_box.lo[a] -= 2.0 * r_max;  // 2: a sphere may sit up to the Verlet margin outside
      solid_box.hi[a] += 2.0 * r_max;
    }
  std::size_t n_mechanical = 0, mechanical_contacts = 0;
  for (std::size_t i = 0; i < n; ++i) {
    resultant_sum += sp.force[i].norm();
    solid += geometry::sphere_volume_in_box(sp.position[i], sp.radius[i], solid_box);
    if (contacts_of[i] >= 2) {
      ++n_mechanical;
      mechanical_contacts += static_cast<std::size_t>(contacts_of[i]);
    }
  }
  m.unbalanced_force = (n_touching > 0 && contact_force_sum > 0.0)
                           ? (resultant_sum / static_cast<Real>(n)) / (contact_force_sum / static_cast<Real>(n_touching))
                           : 0.0;
  m.coordination = n > 0 ? 2.0 * static_cast<Real>(m.n_contacts) / static_cast<Real>(n) : 0.0;
  m.mechanical_coordination = n_mechanical > 0 ? static_cast<Real>(mechanical_contacts) / static_cast<Real>(n_mechanical) : 0.0;
  const EnergyBalance e = engine.energy();
  m.kinetic_energy = e.kinetic;
  m.elastic_energy = e.elastic;
  const Real volume = m.box.volume();
  m.porosity = 1.0 - solid / volume;
  m.stress = 0.5 * (fabric + fabric.transpose()) / volume;
  m.mean_stress = m.stress.trace() / 3.0;
  for (int w = 0; w < n_walls; ++w) m.wall_stress[static_cast<std::size_t>(w)] = engine.walls().stress(w);
  return m;
}

}  // namespace p2f::dem
