#pragma once
/// \file Fields on a regular lattice (the lattice-Boltzmann model's velocity and pressure) as
/// HDF5 with an XDMF companion (3DCoRectMesh, one value per lattice node as a Cell attribute),
/// which ParaView opens directly.

#include "core/types.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace p2f::io {

struct LatticeField {
  std::string name;            ///< Dataset name, e.g. "velocity_z".
  std::string units;           ///< SI symbol.
  int components = 1;          ///< 1 (scalar) or 3 (vector).
  std::vector<double> values;  ///< components x nodes, node index i + n0 (j + n1 k).
};

struct LatticeFields {
  std::array<std::int64_t, 3> n{0, 0, 0};  ///< Nodes per axis.
  Real h = 0;                              ///< Node spacing [m].
  Vec3 origin = Vec3::Zero();              ///< Lattice corner [m]; node centres at origin + (i + 1/2) h.
  std::vector<std::int64_t> solid;         ///< 1 on solid nodes.
  std::vector<LatticeField> fields;
  std::string configuration;               ///< The resolved scenario (YAML), stored as a string.
  std::string lattice_options;             ///< The lattice's own options (JSON), stored as a string.
};

/// Writes `path` (HDF5, atomically) and `<stem>.xdmf` beside it.
void write_lattice_fields(const std::string& path, const LatticeFields& fields);

}  // namespace p2f::io
