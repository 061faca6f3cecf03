#pragma once
/// \file The pore mesh as ParaView tetrahedra: sphere centres, and for each boundary cell its
/// wall vertices placed at the projection of the cell's sphere centroid on the wall.

#include "io/results_file.hpp"
#include "particles/particle_set.hpp"
#include "triangulation/pore_mesh.hpp"

namespace p2f::sim {

/// Points and cells only; the caller adds the cell fields.
io::PoreFrame pore_mesh_frame(const triangulation::PoreMesh& mesh, const particles::ParticleSet& spheres);

}  // namespace p2f::sim
