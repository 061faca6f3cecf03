#pragma once
/// \file Options of the coupled DEM-PFV cycle (YAML section `coupling`): plain data
/// (coupled_flow.hpp runs the cycle with them).

#include "core/types.hpp"

#include <cstdint>

namespace p2f::sim {

/// Options of the coupling (YAML section `coupling`).
struct CouplingParams {
  /// Bulk modulus of the fluid [Pa], >= 0; 0: incompressible.
  Real bulk_modulus = 0.0;
  /// Remesh at least every this many steps [-], >= 0; 0: only by displacement.
  std::int64_t remesh_interval = 0;
  /// Remesh when a sphere or a wall has moved this many smallest radii since the mesh [-], > 0.
  Real remesh_displacement = 0.05;
  /// Viscous part of the fluid forces (docs/model.md section 6); false keeps the pressure part.
  bool viscous_forces = true;
  /// Buoyancy -rho_f V g on each sphere (with the DEM's gravity).
  bool buoyancy = false;
  /// Fluid density [kg/m^3], > 0 (buoyancy).
  Real fluid_density = 1000.0;
  /// Solve the pressures every this many steps [-], >= 0; the forces are held in between. The
  /// drag rate given to the engine is multiplied by it (a force held for k steps acts as a k
  /// times stiffer explicit drag), so the time step stays stable. 1: every step (the mass
  /// balance of every step). 0: chosen at each remesh as the largest k <= max_auto_solve_interval
  /// with lambda k dt <= auto_drag_per_solve (the drag relaxes the velocities by at most that
  /// fraction between two solves): 1 for a viscous fluid that sets the time step, ~10-20 with
  /// water, where a solve per step is wasted work.
  std::int64_t solve_interval = 0;
  static constexpr Real auto_drag_per_solve = 0.05;
  static constexpr std::int64_t max_auto_solve_interval = 20;
  /// Power iterations of the drag-rate estimate per remesh [-], >= 1.
  int drag_iterations = 12;
  /// Steps a remesh may take in a background thread [-], >= 0: when a remesh is due, the new
  /// mesh (triangulation, geometry, operators, factorisation, drag rate) is built from the
  /// spheres of that step while the run goes on with the old one, and put in place exactly this
  /// many steps later, waiting for it if needed, so that the results do not depend on the
  /// machine's speed. 0: remesh in the foreground. Worth it when the DEM leaves a core free.
  std::int64_t background_remesh = 0;
  /// Threads of a solved step [-], 1 or 2: with 2 the pressure solve and the fluid forces run
  /// on one core while the contact forces run on the other (the same results to the last bit).
  int threads = 1;

  void validate() const;
};

}  // namespace p2f::sim
