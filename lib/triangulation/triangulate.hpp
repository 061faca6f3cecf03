#pragma once
/// \file Building the pore mesh from a packing (CGAL Regular_triangulation_3, confined to
/// triangulate.cpp).

#include "particles/packing.hpp"
#include "core/error.hpp"
#include "triangulation/pore_mesh.hpp"

namespace p2f::triangulation {

/// Regular triangulation of the sphere centres weighted by R^2, plus one huge sphere per box
/// wall. Exact predicates, inexact constructions (the mesh uses no CGAL construction: power
/// centres are computed by the pore model). Range insertion with spatial sorting.
/// Throws InputError for an empty packing, an invalid box, a sphere centre outside the box or
/// a non-finite coordinate or radius (naming the sphere).
PoreMesh triangulate(const particles::Packing& packing, const TriangulationParams& params = {});

/// A periodic packing too small or too loose for CGAL's periodic triangulation (its 1-sheeted
/// covering): the caller may mesh copies of the cell instead.
class PeriodicCoverError : public InputError {
 public:
  using InputError::InputError;
};

/// Benchmark floor: seconds CGAL needs to insert the same weighted points (spheres and wall
/// spheres, range insertion with spatial sorting) and nothing else.
double bare_insertion_seconds(const particles::Packing& packing, const TriangulationParams& params = {});

/// CGAL's version string.
std::string cgal_version();

}  // namespace p2f::triangulation
