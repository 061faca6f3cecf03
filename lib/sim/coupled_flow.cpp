#include "sim/coupled_flow.hpp"

#include "core/error.hpp"
#include "geometry/measures.hpp"
#include "triangulation/triangulate.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <future>
#include <limits>

namespace p2f::sim {

void CouplingParams::validate() const {
  auto bad = [](std::string_view key, double v, std::string_view rule) {
    return input_error({}, fmt::format("coupling.{}", key), fmt::format("{}", v), rule);
  };
  if (!(bulk_modulus >= 0) || !std::isfinite(bulk_modulus)) throw bad("bulk_modulus", bulk_modulus, "must be >= 0");
  if (remesh_interval < 0) throw bad("remesh_interval", static_cast<double>(remesh_interval), "must be >= 0");
  if (!(remesh_displacement > 0) || !std::isfinite(remesh_displacement))
    throw bad("remesh_displacement", remesh_displacement, "must be > 0");
  if (!(fluid_density > 0) || !std::isfinite(fluid_density)) throw bad("fluid_density", fluid_density, "must be > 0");
  if (drag_iterations < 1) throw bad("drag_iterations", drag_iterations, "must be >= 1");
  if (solve_interval < 0) throw bad("solve_interval", static_cast<double>(solve_interval), "must be >= 0");
  if (background_remesh < 0) throw bad("background_remesh", static_cast<double>(background_remesh), "must be >= 0");
  if (threads < 1 || threads > 2) throw bad("threads", threads, "must be 1 or 2");
}

/// Everything built per mesh.
struct CoupledFlow::Mesh {
  particles::Packing packing;  // the spheres and box the mesh was built from
  triangulation::PoreMesh mesh;
  pfv::PoreGeometry geometry;
  pfv::FluidForceOperator forces;
  pfv::VolumeRateOperator volumes;
  std::unique_ptr<pfv::PoreFlow> flow;
  std::int64_t step = 0;  // engine step of the mesh
  // How it was prepared (a restart prepares it the same way, so that its factorisation, done
  // by the drag estimate's solves, is the same to the last bit): the time step of the drag
  // estimate and whether it ran in a background thread (BLAS may split its work differently
  // there).
  Real estimate_dt = 0.0;
  bool background = false;
  Real min_radius = 0.0;  // smallest radius at the mesh (the remesh displacement's unit)
};

CoupledFlow::CoupledFlow(const pfv::FlowParams& flow, const CouplingParams& coupling,
                         const linalg::SolverParams& solver)
    : flow_(flow), coupling_(coupling), solver_(solver) {
  // BLAS on one thread unless asked otherwise: the per-step back-substitutions are memory-bound
  // and threaded BLAS costs them more than it gains (0.81 against 2.1 ms per solve of 5 700
  // unknowns on a loaded 2-core machine), and a fixed thread count keeps each factorisation,
  // hence the run, the same to the last bit wherever it is computed (foreground or background
  // remesh, restart).
  if (solver_.threads == 0) solver_.threads = 1;
  flow_.validate();
  coupling_.validate();
  solver_.validate();
}

CoupledFlow::~CoupledFlow() = default;

const triangulation::PoreMesh& CoupledFlow::mesh() const {
  if (!mesh_) throw RunError("coupled flow: no mesh yet");
  return mesh_->mesh;
}

const pfv::PoreGeometry& CoupledFlow::geometry() const {
  if (!mesh_) throw RunError("coupled flow: no mesh yet");
  return mesh_->geometry;
}

bool CoupledFlow::remesh_due(const dem::DemEngine& engine) const {
  if (!mesh_) return true;
  if (coupling_.remesh_interval > 0 && engine.step_count() - mesh_->step >= coupling_.remesh_interval) return true;
  const particles::ParticleSet& now = engine.particles();
  const particles::ParticleSet& then = mesh_->packing.spheres;
  const Real limit2 = std::pow(coupling_.remesh_displacement * mesh_->min_radius, 2);
  for (std::size_t i = 0; i < now.n(); ++i)
    if ((now.position[i] - then.position[i]).squaredNorm() > limit2) return true;
  const Box& b = engine.walls().box;
  const Box& b0 = mesh_->packing.box;
  return ((b.lo - b0.lo).cwiseAbs().maxCoeff() > std::sqrt(limit2)) || ((b.hi - b0.hi).cwiseAbs().maxCoeff() > std::sqrt(limit2));
}

std::unique_ptr<CoupledFlow::Mesh> CoupledFlow::build_mesh(particles::Packing packing, std::int64_t step) const {
  auto next = std::make_unique<Mesh>();
  next->packing = std::move(packing);
  next->step = step;
  const std::vector<Real>& radius = next->packing.spheres.radius;
  next->min_radius = radius.empty() ? 0.0 : *std::min_element(radius.begin(), radius.end());
  next->mesh = triangulation::triangulate(next->packing);
  std::vector<pfv::ThroatShares> shares;
  next->geometry = pfv::compute_pore_geometry(next->mesh, next->packing.spheres, flow_, &shares);
  pfv::FluidForceParams fp;
  fp.viscous = coupling_.viscous_forces;
  next->forces = pfv::build_force_operator(next->mesh, next->geometry, shares, next->packing.spheres.n(), fp);
  next->volumes = pfv::build_volume_rates(next->mesh, next->packing.spheres);
  next->flow = std::make_unique<pfv::PoreFlow>(next->mesh, next->geometry, solver_);
  return next;
}

CoupledFlow::Prepared CoupledFlow::prepare(particles::Packing packing, std::int64_t step, Real dt,
                                           const pfv::BoundaryConditions& bc) const {
  Stopwatch clock;
  Prepared p;
  p.mesh = build_mesh(std::move(packing), step);
  p.mesh->estimate_dt = dt;
  p.drag_rate = estimate_drag_rate(*p.mesh, dt, bc);
  p.seconds = clock.seconds();
  return p;
}

void CoupledFlow::remesh(dem::DemEngine& engine) {
  Stopwatch clock;
  pending_ = {};  // a background build in flight is superseded
  adopt(prepare(current_packing(engine), engine.step_count(), engine.time_step(), bc_), engine);
  times_.remesh += clock.seconds();
}

particles::Packing CoupledFlow::current_packing(const dem::DemEngine& engine) {
  particles::Packing now;
  now.box = engine.walls().box;
  now.spheres = engine.particles();
  return now;
}

particles::Packing CoupledFlow::stored_packing(const MeshSource& source, const dem::DemEngine& engine) {
  const std::size_t n = engine.particles().n();
  if (source.position.size() != n || source.radius.size() != n)
    throw RunError(fmt::format("coupled flow: a stored mesh source has {} spheres, the engine {}",
                               source.position.size(), n));
  particles::Packing p;
  p.box = source.box;
  p.spheres = engine.particles();
  p.spheres.position = source.position;
  p.spheres.radius = source.radius;
  return p;
}

void CoupledFlow::launch(particles::Packing packing, std::int64_t step, std::int64_t swap_step, Real dt) {
  pending_source_ = MeshSource{packing.box, packing.spheres.position, packing.spheres.radius, step, dt, true};
  pending_swap_step_ = swap_step;
  pending_ = std::async(std::launch::async, [this, packing = std::move(packing), step, dt, bc = bc_]() mutable {
    Prepared p = prepare(std::move(packing), step, dt, bc);
    p.mesh->background = true;
    return p;
  });
}

void CoupledFlow::adopt(Prepared next, dem::DemEngine& engine) {
  // A compressible fluid carries its pressures over: each new cell takes the mean of its
  // spheres' old pressures (a sphere's: the mean of its old cells').
  if (coupling_.bulk_modulus > 0 && mesh_ && !solution_.cell_pressure.empty()) {
    const std::size_t n = engine.particles().n();
    std::vector<Real> sum(n, 0.0);
    std::vector<int> count(n, 0);
    for (std::size_t k = 0; k < mesh_->mesh.n_cells(); ++k)
      for (triangulation::VertexRef v : mesh_->mesh.cell_vertices[k])
        if (!triangulation::is_wall(v)) {
          sum[static_cast<std::size_t>(v)] += solution_.cell_pressure[k];
          ++count[static_cast<std::size_t>(v)];
        }
    std::vector<Real> carried(next.mesh->mesh.n_cells(), 0.0);
    for (std::size_t k = 0; k < next.mesh->mesh.n_cells(); ++k) {
      Real s = 0;
      int c = 0;
      for (triangulation::VertexRef v : next.mesh->mesh.cell_vertices[k])
        if (!triangulation::is_wall(v) && count[static_cast<std::size_t>(v)] > 0) {
          s += sum[static_cast<std::size_t>(v)] / count[static_cast<std::size_t>(v)];
          ++c;
        }
      carried[k] = c > 0 ? s / c : 0.0;
    }
    solution_.cell_pressure = std::move(carried);
  } else {
    solution_.cell_pressure.assign(next.mesh->mesh.n_cells(), 0.0);
  }
  mesh_ = std::move(next.mesh);
  locate_sources();
  ++times_.remeshes;
  drag_rate_ = next.drag_rate;
  solve_interval_ = coupling_.solve_interval;
  if (solve_interval_ == 0) {  // automatic: lambda k dt <= auto_drag_per_solve at the drag-free step
    const Real dt0 = engine.params().time_step > 0
                         ? engine.params().time_step
                         : engine.params().time_step_safety * dem::stable_time_step(engine.critical_time_step(), 0.0);
    const Real k = drag_rate_ > 0 ? std::floor(CouplingParams::auto_drag_per_solve / (drag_rate_ * dt0))
                                  : static_cast<Real>(CouplingParams::max_auto_solve_interval);
    solve_interval_ = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::min<Real>(k, 1e6)), 1,
                                               CouplingParams::max_auto_solve_interval);
  }
  engine.set_drag_rate(drag_rate_ * static_cast<Real>(solve_interval_));
  const Real stable = engine.stable_time_step();
  if (engine.params().time_step > 0 && engine.params().time_step > stable)
    throw RunError(fmt::format(
        "coupled flow: dem.time_step = {:.4g} s exceeds the coupled stable step {:.4g} s (contact "
        "critical step {:.4g} s, fluid drag rate {:.4g} 1/s with viscosity {:g} Pa s, solved every {} "
        "steps); lower dem.time_step or set it to 0 (automatic)",
        engine.params().time_step, stable, engine.critical_time_step(), drag_rate_, flow_.viscosity,
        solve_interval_));
  spdlog::debug("coupled flow: mesh of step {} in use at step {}: {} cells, {} pores, built in {:.3f} s; drag rate "
                "{:.4g} 1/s, solved every {} steps, stable step {:.4g} s (contacts alone {:.4g} s)",
                mesh_->step, engine.step_count(), mesh_->mesh.n_cells(), mesh_->flow->n_pores(), next.seconds,
                drag_rate_, solve_interval_, stable, engine.critical_time_step());
}

void CoupledFlow::set_sources(std::vector<PointSource> sources) {
  for (const PointSource& q : sources)
    if (!q.position.allFinite() || !std::isfinite(q.rate))
      throw RunError("coupled flow: a point source needs a finite position and rate");
  sources_ = std::move(sources);
  locate_sources();
  last_solve_step_ = -1;  // solved anew at the next update
}

void CoupledFlow::set_face_flows(const std::array<Real, n_walls>& inflow) {
  for (int w = 0; w < n_walls; ++w) {
    const Real q = inflow[static_cast<std::size_t>(w)];
    if (!std::isfinite(q)) throw RunError(fmt::format("coupled flow: the flow through {} is not finite", wall_name(w)));
    if (q != 0 && bc_[static_cast<std::size_t>(w)].imposed_pressure)
      throw RunError(fmt::format("coupled flow: face {} has both an imposed pressure and an imposed flow",
                                 wall_name(w)));
  }
  face_flow_ = inflow;
  locate_sources();
  last_solve_step_ = -1;
}

Real CoupledFlow::source_rate() const {
  Real total = 0;
  for (const PointSource& q : sources_) total += q.rate;
  return total;
}

void CoupledFlow::locate_sources() {
  source_cells_.clear();
  face_flow_cells_.clear();
  if (!mesh_) return;
  std::array<Real, n_walls> footprint{};
  for (const pfv::FluidForceOperator::WallTerm& t : mesh_->forces.wall_terms)
    footprint[static_cast<std::size_t>(t.wall)] += t.area;
  for (const pfv::FluidForceOperator::WallTerm& t : mesh_->forces.wall_terms) {
    const auto w = static_cast<std::size_t>(t.wall);
    if (face_flow_[w] != 0 && footprint[w] > 0)
      face_flow_cells_.emplace_back(static_cast<std::size_t>(t.cell), face_flow_[w] * t.area / footprint[w]);
  }
  const std::vector<Vec3>& centre = mesh_->geometry.power_centre;
  if (!sources_.empty() && centre.empty()) throw RunError("coupled flow: a point source in a mesh without cells");
  for (const PointSource& q : sources_) {
    std::size_t best = 0;
    Real best_d2 = std::numeric_limits<Real>::infinity();
    for (std::size_t k = 0; k < centre.size(); ++k)
      if (const Real d2 = (centre[k] - q.position).squaredNorm(); d2 < best_d2) best_d2 = d2, best = k;
    source_cells_.push_back(best);
  }
}

CoupledFlowState CoupledFlow::state() const {
  CoupledFlowState st;
  if (mesh_) {
    st.mesh = MeshSource{mesh_->packing.box, mesh_->packing.spheres.position, mesh_->packing.spheres.radius,
                         mesh_->step,        mesh_->estimate_dt,              mesh_->background};
    st.warm_start = mesh_->flow->warm_start();
  }
  st.solution = solution_;
  st.solution.solver = {};
  st.solution.assemble_s = st.solution.flux_s = 0.0;
  st.drag_rate = drag_rate_;
  st.worst_mass_balance = worst_mass_balance_;
  st.last_solve_step = last_solve_step_;
  st.previous_solve_step = previous_solve_step_;
  st.solve_interval = solve_interval_;
  st.counts = times_;
  st.counts.volume_rates = st.counts.solve = st.counts.forces = st.counts.remesh = 0.0;
  if (pending_.valid()) {
    st.pending = pending_source_;
    st.pending_swap_step = pending_swap_step_;
  }
  return st;
}

void CoupledFlow::restore(const CoupledFlowState& st, const dem::DemEngine& engine) {
  Stopwatch clock;
  mesh_.reset();
  if (const std::optional<MeshSource>& m = st.mesh) {
    particles::Packing then = stored_packing(*m, engine);
    auto rebuild = [&] { return prepare(std::move(then), m->step, m->dt, bc_).mesh; };
    mesh_ = m->background ? std::async(std::launch::async, rebuild).get() : rebuild();
    mesh_->background = m->background;
    if (st.solution.cell_pressure.size() != mesh_->mesh.n_cells())
      throw RunError(fmt::format("coupled flow: the stored solution has {} cells, the rebuilt mesh {}",
                                 st.solution.cell_pressure.size(), mesh_->mesh.n_cells()));
    mesh_->flow->set_warm_start(st.warm_start);
  }
  locate_sources();
  solution_ = st.solution;
  drag_rate_ = st.drag_rate;
  worst_mass_balance_ = st.worst_mass_balance;
  last_solve_step_ = st.last_solve_step;
  previous_solve_step_ = st.previous_solve_step;
  solve_interval_ = st.solve_interval;
  times_ = st.counts;
  pending_ = {};
  if (st.pending)
    launch(stored_packing(*st.pending, engine), st.pending->step, st.pending_swap_step, st.pending->dt);
  times_.remesh = clock.seconds();
}

Real CoupledFlow::estimate_drag_rate(Mesh& m, Real dt, const pfv::BoundaryConditions& bc) const {
  // Power iteration on v -> M^-1 C v: the fluid force of the pressures that velocities v
  // create, with homogeneous conditions (imposed pressures 0, no previous pressure).
  const particles::ParticleSet& sp = m.packing.spheres;
  const std::size_t n = sp.n();
  if (n == 0) return 0.0;
  pfv::BoundaryConditions homogeneous = bc;
  for (auto& f : homogeneous) f.pressure = 0.0;
  bool any = coupling_.bulk_modulus > 0;
  for (const auto& f : homogeneous) any |= f.imposed_pressure;
  if (!any) return 0.0;  // undrained and incompressible: refused at the first solve
  std::vector<Vec3> v(n);
  for (std::size_t i = 0; i < n; ++i)  // a fixed, rough start: every component excited
    v[i] = Vec3(std::sin(1.0 + 12.9898 * static_cast<Real>(i)), std::sin(2.0 + 78.233 * static_cast<Real>(i)),
                std::sin(3.0 + 37.719 * static_cast<Real>(i)));
  auto mass_norm = [&](const std::vector<Vec3>& x) {
    Real s = 0;
    for (std::size_t i = 0; i < n; ++i) s += sp.mass[i] * x[i].squaredNorm();
    return std::sqrt(s);
  };
  const std::array<Real, n_walls> still{};
  std::vector<Real> zero(m.mesh.n_cells(), 0.0);
  std::vector<Real> rates;
  std::vector<Vec3> f;
  std::array<Real, n_walls> wall_force{};
  Real lambda = 0.0;
  for (int it = 0; it < coupling_.drag_iterations; ++it) {
    const Real norm = mass_norm(v);
    if (!(norm > 0)) return lambda;
    for (Vec3& x : v) x /= norm;
    pfv::cell_volume_rates(m.mesh, m.volumes, v, still, rates);
    pfv::TransientTerms terms;
    terms.volume_rate = rates;
    terms.bulk_modulus = coupling_.bulk_modulus;
    terms.dt = dt;
    terms.previous_pressure = zero;
    const pfv::FlowSolution s = m.flow->solve(homogeneous, terms);
    pfv::apply_force_operator(m.forces, s.cell_pressure, f, wall_force);
    for (std::size_t i = 0; i < n; ++i) v[i] = -f[i] / sp.mass[i];
    lambda = mass_norm(v);
  }
  // Power iteration approaches the largest rate from below: 10 % margin.
  return 1.1 * lambda;
}

void CoupledFlow::before_step(dem::DemEngine& engine) { update(engine, true); }

void CoupledFlow::final_update(dem::DemEngine& engine) { update(engine, false); }

void CoupledFlow::update(dem::DemEngine& engine, bool step_follows) {
  bool fresh = false;
  if (pending_.valid()) {
    if (engine.step_count() >= pending_swap_step_) {  // put in place, waiting if not ready
      Stopwatch clock;
      adopt(pending_.get(), engine);
      times_.remesh += clock.seconds();
      fresh = true;
    }
  } else if (remesh_due(engine)) {
    if (mesh_ && coupling_.background_remesh > 0) {
      launch(current_packing(engine), engine.step_count(), engine.step_count() + coupling_.background_remesh,
             engine.time_step());
    } else {
      remesh(engine);
      fresh = true;
    }
  }
  ++times_.steps;
  // Between solves the forces of the last one stay in the engine's external forces.
  if (!fresh && last_solve_step_ >= 0 && engine.step_count() - last_solve_step_ < solve_interval_) return;
  last_solve_step_ = engine.step_count();
  const bool overlap = coupling_.threads >= 2 && step_follows;
  if (!overlap) {
    solve_and_load(engine);
    return;
  }
  // The contact forces need positions and velocities only, the fluid solve velocities only:
  // the two run side by side and write disjoint arrays (slots; external forces), so the step is
  // the same to the last bit as the sequential one. The contacts stay on the calling thread,
  // which integrates next: the slots it wrote are in its cache (on the other core, reading them
  // back cost the integration ~35 us of the ~45 the overlap saves). The fluid's own tasks (the
  // sweeps' two subtrees, half the force operator) go to whichever thread is free.
  std::exception_ptr contact_failure, fluid_failure;
#pragma omp parallel num_threads(2)
  {
    const int me = omp_get_thread_num(), team = omp_get_num_threads();
    if (me == 0) {
      try {
        engine.compute_contact_forces();
      } catch (...) {
        contact_failure = std::current_exception();
      }
    }
    if (me == team - 1) {
      try {
        solve_and_load(engine);
      } catch (...) {
        fluid_failure = std::current_exception();
      }
    }
  }
  if (fluid_failure) std::rethrow_exception(fluid_failure);
  if (contact_failure) std::rethrow_exception(contact_failure);
}

void CoupledFlow::solve_and_load(dem::DemEngine& engine) {
  particles::ParticleSet& sp = engine.particles();
  Stopwatch clock;
  pfv::cell_volume_rates(mesh_->mesh, mesh_->volumes, sp.velocity, engine.walls().velocity, rates_);
  for (std::size_t i = 0; i < sources_.size(); ++i) rates_[source_cells_[i]] -= sources_[i].rate;
  for (const auto& [cell, q] : face_flow_cells_) rates_[cell] -= q;
  times_.volume_rates += clock.seconds();
  clock.restart();
  pfv::TransientTerms terms;
  terms.volume_rate = rates_;
  terms.bulk_modulus = coupling_.bulk_modulus;
  // The storage term beta (p - p_old) / dt spans the steps since the solve of p_old: k steps
  // when the pressures are solved every k steps (with the current step for the steps between).
  const std::int64_t since = previous_solve_step_ >= 0 ? engine.step_count() - previous_solve_step_ : 1;
  terms.dt = engine.time_step() * static_cast<Real>(std::max<std::int64_t>(1, since));
  previous_solve_step_ = engine.step_count();
  const std::vector<Real> previous = coupling_.bulk_modulus > 0 ? solution_.cell_pressure : std::vector<Real>{};
  terms.previous_pressure = previous;
  solution_ = mesh_->flow->solve(bc_, terms);
  for (int w = 0; w < n_walls; ++w)  // the imposed face flows: reported as such, not as sources
    if (const Real q = face_flow_[static_cast<std::size_t>(w)]; q != 0) {
      solution_.face_inflow[static_cast<std::size_t>(w)] += q;
      solution_.net_inflow += q;
      solution_.volume_rate += q;
    }
  if (solution_.refactorised) ++times_.factorisations;
  worst_mass_balance_ = std::max(worst_mass_balance_, solution_.mass_balance_error);
  times_.solve += clock.seconds();
  clock.restart();
  std::array<Real, n_walls> wall_force{};
  pfv::apply_force_operator(mesh_->forces, solution_.cell_pressure, forces_, wall_force);
  const Vec3 g = engine.params().gravity;
  const bool buoyant = coupling_.buoyancy && g.squaredNorm() > 0;
  for (std::size_t i = 0; i < sp.n(); ++i) {
    sp.external_force[i] = forces_[i];
    if (buoyant) sp.external_force[i] -= coupling_.fluid_density * geometry::ball_volume(sp.radius[i]) * g;
  }
  engine.set_wall_external_force(wall_force);
  times_.forces += clock.seconds();
  ++times_.solves;
}

}  // namespace p2f::sim
