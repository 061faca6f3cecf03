#pragma once
/// \file The coupled DEM-PFV cycle (docs/model.md section 7, Fig. 3 of the paper).
///
/// Before each DEM step: sphere and wall velocities -> dV/dt of every cell (exact derivatives of
/// the cell volumes, frozen at the mesh) -> pressure solve (factorisation of the mesh reused, one
/// back-substitution) -> fluid forces on the spheres and loads on the walls (cached operator) ->
/// the engine's external forces. The mesh, its geometry and operators are rebuilt when a sphere
/// or a wall has moved by `remesh_displacement` smallest radii since the last mesh, or every
/// `remesh_interval` steps.
///
/// Stability: the explicit coupling acts as a drag -C v on the spheres. At each remesh the
/// largest rate lambda of M^-1 C is estimated by power iteration on the actual operator (a few
/// solves) and given to the engine, whose automatic step shrinks to stay stable; a fixed
/// dem.time_step above the coupled stable step is refused (RunError naming both).

#include "core/timer.hpp"
#include "dem/engine.hpp"
#include "linalg/spd_solver.hpp"
#include "particles/packing.hpp"
#include "pfv/fluid_forces.hpp"
#include "pfv/pore_flow.hpp"
#include "pfv/volume_rates.hpp"
#include "sim/coupling_params.hpp"

#include <future>
#include <memory>
#include <optional>

namespace p2f::sim {


/// Fluid injected at a point (YAML `stages.<name>.injection`): a source of `rate` in the pore
/// whose centre (the cell's power centre) is nearest `position`, located again at each remesh.
struct PointSource {
  Vec3 position = Vec3::Zero();  ///< [m]
  Real rate = 0.0;               ///< Volume injected per second [m^3/s]; negative: extraction.
};

/// Wall-clock time of each phase of the coupled steps [s].
struct CouplingTimes {
  double volume_rates = 0, solve = 0, forces = 0, remesh = 0;
  std::int64_t steps = 0, solves = 0, remeshes = 0, factorisations = 0;
};

/// The spheres and box a mesh is (or is being) built from, and how: enough to build the same
/// mesh, operators and factorisation again, to the last bit.
struct MeshSource {
  Box box;
  std::vector<Vec3> position;  ///< Per sphere, in the engine's order [m].
  std::vector<Real> radius;    ///< [m]
  std::int64_t step = 0;       ///< Engine step of the spheres.
  Real dt = 0.0;               ///< Time step of the mesh's drag estimate [s].
  bool background = false;     ///< Prepared in a background thread.
};

/// What a checkpoint keeps of the coupling so that a restarted run continues bit for bit: the
/// source of the current mesh, the last solution (previous pressures of a compressible fluid,
/// the face flows reported between solves), the drag rate, counters and a background remesh
/// in flight.
struct CoupledFlowState {
  std::optional<MeshSource> mesh;
  pfv::FlowSolution solution;        ///< Without solver report and timings.
  std::vector<Real> warm_start;      ///< The pressure system's last unknowns (iterative solvers).
  Real drag_rate = 0.0;
  std::int64_t solve_interval = 1;
  Real worst_mass_balance = 0.0;
  std::int64_t last_solve_step = -1;
  /// Step of the solution held (the previous pressures of a compressible fluid's storage term),
  /// kept across remeshes and new conditions; -1 before the first solve.
  std::int64_t previous_solve_step = -1;
  CouplingTimes counts;              ///< Counters carried on; the times restart from 0.
  /// A background remesh in flight, and the step it is put in place at.
  std::optional<MeshSource> pending;
  std::int64_t pending_swap_step = 0;
};

/// The counters (the times are measured anew after a restart).
template <class Self, class V>
  requires state::Of<Self, CouplingTimes>
void describe(Self& c, V& v) {
  v.field("steps", c.steps, "1");
  v.field("solves", c.solves, "1");
  v.field("remeshes", c.remeshes, "1");
  v.field("factorisations", c.factorisations, "1");
}

template <class Self, class V>
  requires state::Of<Self, MeshSource>
void describe(Self& m, V& v) {
  v.group("box", m.box);
  v.field("position", m.position, "m", state::Per::sphere);
  v.field("radius", m.radius, "m", state::Per::sphere);
  v.field("step", m.step, "1");
  v.field("dt", m.dt, "s");
  v.field("background", m.background, "1");
}

template <class Self, class V>
  requires state::Of<Self, CoupledFlowState>
void describe(Self& s, V& v) {
  v.optional("mesh", s.mesh);
  v.group("solution", s.solution);
  v.field("warm_start", s.warm_start, "Pa", state::Per::any);
  v.field("drag_rate", s.drag_rate, "1/s");
  v.field("solve_interval", s.solve_interval, "1");
  v.field("worst_mass_balance", s.worst_mass_balance, "1");
  v.field("last_solve_step", s.last_solve_step, "1");
  v.field("previous_solve_step", s.previous_solve_step, "1");
  v.group("counts", s.counts);
  v.optional("pending", s.pending);
  v.field("pending_swap_step", s.pending_swap_step, "1");
}

class CoupledFlow {
 public:
  CoupledFlow(const pfv::FlowParams& flow, const CouplingParams& coupling, const linalg::SolverParams& solver);
  /// Waits for a background remesh in flight.
  ~CoupledFlow();
  CoupledFlow(const CoupledFlow&) = delete;  // a background remesh refers to this object
  CoupledFlow& operator=(const CoupledFlow&) = delete;

  /// Pressure conditions on the faces from now on.
  void set_conditions(const pfv::BoundaryConditions& bc) {
    bc_ = bc;
    last_solve_step_ = -1;  // solved anew at the next update
  }
  const pfv::BoundaryConditions& conditions() const { return bc_; }
  /// Imposed flows into the sample through faces from now on [m^3/s] (0: none), spread over
  /// the pores on the face by their footprint on it; a face cannot have both a flow and a
  /// pressure (RunError). The solutions then report them in face_inflow, and their volume_rate
  /// is the pores' own.
  void set_face_flows(const std::array<Real, n_walls>& inflow);
  /// The cells the face flows enter, each with its rate [m^3/s] (its share of its face's flow).
  const std::vector<std::pair<std::size_t, Real>>& face_flow_cells() const { return face_flow_cells_; }
  /// Point sources from now on (located on the current mesh and at each remesh).
  void set_sources(std::vector<PointSource> sources);
  /// Cell of the current mesh that each source feeds.
  const std::vector<std::size_t>& source_cells() const { return source_cells_; }
  /// Total rate of the sources [m^3/s] (in the solutions' volume_rate with the opposite sign:
  /// a source is a pore whose volume shrinks at that rate).
  Real source_rate() const;

  /// One coupled update before `engine.step()`: remesh if due, solve, set the engine's external
  /// forces (fluid + buoyancy) and the walls' fluid loads. Throws RunError for a fixed time
  /// step above the coupled stable step, or when the pressure solve fails.
  void before_step(dem::DemEngine& engine);
  /// The same update for the engine's state as it is when no step follows (the end of a
  /// stage): with coupling.threads 2, before_step() also computes the coming step's contact
  /// forces ahead, which only a step may consume (DemEngine::compute_contact_forces).
  void final_update(dem::DemEngine& engine);
  /// Rebuilds the mesh, geometry, operators and pressure system for the engine's current state.
  void remesh(dem::DemEngine& engine);

  /// The state a checkpoint stores.
  CoupledFlowState state() const;
  /// Continues from `state` with the engine restored from the same checkpoint: rebuilds the
  /// mesh from the stored spheres (not from the engine's current positions), the way it was
  /// built (foreground or background, the same drag-estimate solves), restarts a background
  /// remesh that was in flight, and takes the solution and counters as they were. The engine's drag rate is not touched (it is in the
  /// engine's snapshot). RunError when the state does not fit the engine (sphere count) or the
  /// solution does not fit the rebuilt mesh.
  void restore(const CoupledFlowState& state, const dem::DemEngine& engine);

  /// The last solve (pressures per cell of the current mesh).
  const pfv::FlowSolution& solution() const { return solution_; }
  const triangulation::PoreMesh& mesh() const;
  const pfv::PoreGeometry& geometry() const;
  /// Drag rate estimated at the last remesh [1/s].
  Real drag_rate() const { return drag_rate_; }
  /// Steps between solves in use (coupling.solve_interval, or the automatic choice).
  std::int64_t solve_interval() const { return solve_interval_; }
  const CouplingTimes& times() const { return times_; }
  /// Largest relative mass imbalance of any solve so far [-].
  Real worst_mass_balance() const { return worst_mass_balance_; }

 private:
  struct Mesh;
  /// A mesh ready to be put in place, with its drag rate.
  struct Prepared {
    std::unique_ptr<Mesh> mesh;
    Real drag_rate = 0.0;
    double seconds = 0.0;
  };
  std::unique_ptr<Mesh> build_mesh(particles::Packing packing, std::int64_t step) const;
  /// Builds a mesh and estimates its drag rate; touches no member (runs in the background).
  Prepared prepare(particles::Packing packing, std::int64_t step, Real dt, const pfv::BoundaryConditions& bc) const;
  void launch(particles::Packing packing, std::int64_t step, std::int64_t swap_step, Real dt);
  /// Puts `next` in place: carries pressures, locates sources, sets the engine's drag rate.
  void adopt(Prepared next, dem::DemEngine& engine);
  static particles::Packing current_packing(const dem::DemEngine& engine);
  /// The engine's spheres at the positions and radii of `source` (RunError when the counts differ).
  static particles::Packing stored_packing(const MeshSource& source, const dem::DemEngine& engine);
  bool remesh_due(const dem::DemEngine& engine) const;
  /// before_step() or final_update(): remesh if due, solve if due; `step_follows` allows
  /// the contact forces ahead.
  void update(dem::DemEngine& engine, bool step_follows);
  /// The solve of this step: volume rates, pressures, the spheres' and walls' fluid loads.
  void solve_and_load(dem::DemEngine& engine);
  void locate_sources();  // point sources and face flows on the current mesh
  Real estimate_drag_rate(Mesh& mesh, Real dt, const pfv::BoundaryConditions& bc) const;

  pfv::FlowParams flow_;
  CouplingParams coupling_;
  linalg::SolverParams solver_;
  pfv::BoundaryConditions bc_{};
  std::vector<PointSource> sources_;
  std::vector<std::size_t> source_cells_;
  std::array<Real, n_walls> face_flow_{};
  std::vector<std::pair<std::size_t, Real>> face_flow_cells_;  // (cell, rate) of the face flows
  std::unique_ptr<Mesh> mesh_;
  std::future<Prepared> pending_;
  MeshSource pending_source_;
  std::int64_t pending_swap_step_ = 0;
  pfv::FlowSolution solution_;
  std::vector<Real> rates_;
  std::vector<Vec3> forces_;
  Real drag_rate_ = 0.0;
  std::int64_t solve_interval_ = 1;
  Real worst_mass_balance_ = 0.0;
  std::int64_t last_solve_step_ = -1;
  std::int64_t previous_solve_step_ = -1;  ///< CoupledFlowState::previous_solve_step.
  CouplingTimes times_;
};

}  // namespace p2f::sim
