#include "core/box_faces.hpp"

namespace p2f {

namespace {
const char* const wall_names[n_walls] = {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};
}

std::string wall_name(int w) { return (w >= 0 && w < n_walls) ? wall_names[w] : "not_a_wall"; }

int wall_from_name(const std::string& name) {
  for (int w = 0; w < n_walls; ++w)
    if (name == wall_names[w]) return w;
  return -1;
}

}  // namespace p2f
