#include "sim/pore_frame.hpp"

namespace p2f::sim {

io::PoreFrame pore_mesh_frame(const triangulation::PoreMesh& mesh, const particles::ParticleSet& s) {
  using namespace triangulation;
  io::PoreFrame f;
  // A periodic mesh's vertices are sphere images: its cells are drawn whole, those that cross
  // a face of the box sticking out of it.
  f.points = mesh.periodic ? image_spheres(mesh, s).position : s.position;
  f.cells.reserve(mesh.n_cells());
  for (std::size_t k = 0; k < mesh.n_cells(); ++k) {
    const auto& v = mesh.cell_vertices[k];
    Vec3 centroid = Vec3::Zero();
    int n_spheres = 0;
    for (VertexRef x : v)
      if (!is_wall(x)) {
        centroid += f.points[static_cast<std::size_t>(x)];
        ++n_spheres;
      }
    centroid /= n_spheres;
    std::array<std::int64_t, 4> cell{};
    for (std::size_t i = 0; i < 4; ++i) {
      if (!is_wall(v[i])) {
        cell[i] = v[i];
        continue;
      }
      cell[i] = static_cast<std::int64_t>(f.points.size());
      f.points.push_back(project_onto_wall(centroid, wall_of(v[i]), mesh.box));
    }
    f.cells.push_back(cell);
  }
  return f;
}

}  // namespace p2f::sim
