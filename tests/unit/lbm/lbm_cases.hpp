#pragma once
/// Lattices the lbm tests share: simple cubic arrays and empty channels.

#include "lbm/stokes_solver.hpp"
#include "lbm/voxel_grid.hpp"
#include "particles/packing.hpp"

#include <cmath>
#include <numbers>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace p2f::lbm::test {

/// One sphere of solid fraction c at the centre of the unit cube (an sc array's unit cell).
inline particles::Packing sc_cell(double c) {
  particles::Packing p;
  p.box.lo = Vec3::Zero();
  p.box.hi = Vec3::Ones();
  const double r = std::cbrt(3.0 * c / (4.0 * std::numbers::pi));
  p.spheres.add(Vec3(0.5, 0.5, 0.5), r);
  return p;
}

/// The sc cell on n^3 nodes.
inline VoxelGrid sc_grid(double c, std::int64_t n, bool periodic = true) {
  const auto p = sc_cell(c);
  const double d = 2 * p.spheres.radius[0];
  VoxelGrid g = make_grid(p, d * static_cast<double>(n), 1 << 30);
  voxelise(p, {periodic, periodic, periodic}, g);
  return g;
}

/// Zick & Homsy (1982, J. Fluid Mech. 115, Table 2): the drag coefficient K_d = F / (6 pi mu a U)
/// of simple cubic arrays; K / a^2 = 2 / (9 c K_d), U the superficial velocity, a the radius.
struct ZickHomsy {
  double c, Kd;
  double K_over_a2() const { return 2.0 / (9.0 * c * Kd); }
};

/// The table, from data/zick_homsy_1982_sc.csv (`#` comment lines, a `c,K_d` header, then rows);
/// std::runtime_error when the file is missing or malformed.
inline std::vector<ZickHomsy> zick_homsy_sc() {
  const std::string path = std::string(P2F_SOURCE_DIR) + "/data/zick_homsy_1982_sc.csv";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::vector<ZickHomsy> rows;
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      if (line != "c,K_d") throw std::runtime_error(path + ": header '" + line + "' (expected c,K_d)");
      header = true;
      continue;
    }
    ZickHomsy z{};
    if (std::sscanf(line.c_str(), "%lf,%lf", &z.c, &z.Kd) != 2) throw std::runtime_error(path + ": row '" + line + "'");
    rows.push_back(z);
  }
  if (rows.empty()) throw std::runtime_error(path + ": no rows");
  return rows;
}

}  // namespace p2f::lbm::test
