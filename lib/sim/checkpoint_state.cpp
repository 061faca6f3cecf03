#include "sim/checkpoint_state.hpp"

#include "core/error.hpp"

#include <fmt/format.h>

namespace p2f::sim {

ExtrasReader::ExtrasReader(const io::CheckpointExtras& extras, std::string file)
    : extras_(extras), file_(std::move(file)) {}

namespace {

template <class Map>
const typename Map::mapped_type& find(const Map& m, const std::string& file, std::string_view group,
                                      const std::string& name) {
  const auto it = m.find(name);
  if (it == m.end())
    throw InputError(fmt::format("{}: /extras/{}/{} (missing: not a checkpoint of this stage, or written by "
                                 "another version)",
                                 file, group, name));
  return it->second;
}

std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const Vec3& x : v) out.insert(out.end(), {x.x(), x.y(), x.z()});
  return out;
}

std::vector<Vec3> unflatten(const std::vector<double>& v, const ExtrasReader& in, const std::string& name) {
  if (v.size() % 3 != 0)
    throw InputError(fmt::format("{}: /extras/reals/{} ({} values: not a multiple of 3)", in.file(), name, v.size()));
  std::vector<Vec3> out(v.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = Vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
  return out;
}

}  // namespace

const std::vector<double>& ExtrasReader::reals(const std::string& name) const {
  return find(extras_.reals, file_, "reals", name);
}

const std::vector<double>& ExtrasReader::reals(const std::string& name, std::size_t size) const {
  const std::vector<double>& v = reals(name);
  if (v.size() != size)
    throw InputError(fmt::format("{}: /extras/reals/{} ({} values, expected {})", file_, name, v.size(), size));
  return v;
}

const std::vector<std::int64_t>& ExtrasReader::integers(const std::string& name) const {
  return find(extras_.integers, file_, "integers", name);
}

const std::vector<std::int64_t>& ExtrasReader::integers(const std::string& name, std::size_t size) const {
  const std::vector<std::int64_t>& v = integers(name);
  if (v.size() != size)
    throw InputError(fmt::format("{}: /extras/integers/{} ({} values, expected {})", file_, name, v.size(), size));
  return v;
}

std::int64_t ExtrasReader::integer(const std::string& name) const { return integers(name, 1)[0]; }

const std::string& ExtrasReader::string(const std::string& name) const {
  return find(extras_.strings, file_, "strings", name);
}

namespace {

/// A mesh source's reals under `coupling.<name>_*` (its step and flags go with the caller's
/// integers).
void put_source_reals(const std::string& name, const MeshSource& m, io::CheckpointExtras& x) {
  x.reals["coupling." + name + "_box"] = {m.box.lo.x(), m.box.lo.y(), m.box.lo.z(), m.box.hi.x(), m.box.hi.y(), m.box.hi.z()};
  x.reals["coupling." + name + "_position"] = flatten(m.position);
  x.reals["coupling." + name + "_radius"] = m.radius;
  x.reals["coupling." + name + "_dt"] = {m.dt};
}

MeshSource get_source_reals(const std::string& name, const ExtrasReader& in) {
  MeshSource m;
  const std::vector<double>& b = in.reals("coupling." + name + "_box", 6);
  m.box = Box{Vec3(b[0], b[1], b[2]), Vec3(b[3], b[4], b[5])};
  m.position = unflatten(in.reals("coupling." + name + "_position"), in, "coupling." + name + "_position");
  m.radius = in.reals("coupling." + name + "_radius", m.position.size());
  m.dt = in.real("coupling." + name + "_dt");
  return m;
}

}  // namespace

void put_coupled_flow_state(const CoupledFlowState& s, io::CheckpointExtras& x) {
  const pfv::FlowSolution& f = s.solution;
  const CouplingTimes& c = s.counts;
  const MeshSource mesh = s.mesh.value_or(MeshSource{});
  x.integers["coupling.has_mesh"] = {s.mesh ? 1 : 0};
  x.integers["coupling.mesh_step"] = {mesh.step, mesh.background ? 1 : 0};
  put_source_reals("mesh", mesh, x);
  x.reals["coupling.warm_start"] = s.warm_start;
  x.reals["coupling.cell_pressure"] = f.cell_pressure;
  x.integers["coupling.isolated"] = std::vector<std::int64_t>(f.isolated.begin(), f.isolated.end());
  x.reals["coupling.throat_flux"] = f.throat_flux;
  x.reals["coupling.face_inflow"] = std::vector<double>(f.face_inflow.begin(), f.face_inflow.end());
  x.integers["coupling.solution_counts"] = {f.n_unknowns, f.n_isolated_cells, f.refactorised ? 1 : 0};
  x.reals["coupling.solution_sums"] = {f.isolated_void_volume, f.net_inflow,           f.volume_rate,
                                       f.storage_rate,         f.isolated_volume_rate, f.mass_balance_error};
  x.reals["coupling.drag_rate"] = {s.drag_rate};
  x.reals["coupling.worst_mass_balance"] = {s.worst_mass_balance};
  x.integers["coupling.last_solve_step"] = {s.last_solve_step};
  x.integers["coupling.solve_interval"] = {s.solve_interval};
  x.integers["coupling.counts"] = {c.steps, c.solves, c.remeshes, c.factorisations};
  const MeshSource pending = s.pending.value_or(MeshSource{});
  x.integers["coupling.pending"] = {s.pending ? 1 : 0, pending.step, s.pending_swap_step};
  put_source_reals("pending", pending, x);
}

CoupledFlowState get_coupled_flow_state(const ExtrasReader& in) {
  CoupledFlowState s;
  if (in.integer("coupling.has_mesh") != 0) {
    s.mesh = get_source_reals("mesh", in);
    const std::vector<std::int64_t>& ms = in.integers("coupling.mesh_step", 2);
    s.mesh->step = ms[0];
    s.mesh->background = ms[1] != 0;
  }
  s.warm_start = in.reals("coupling.warm_start");
  pfv::FlowSolution& f = s.solution;
  f.cell_pressure = in.reals("coupling.cell_pressure");
  const std::vector<std::int64_t>& iso = in.integers("coupling.isolated");
  f.isolated.assign(iso.begin(), iso.end());
  f.throat_flux = in.reals("coupling.throat_flux");
  const std::vector<double>& q = in.reals("coupling.face_inflow", f.face_inflow.size());
  std::copy(q.begin(), q.end(), f.face_inflow.begin());
  const std::vector<std::int64_t>& n = in.integers("coupling.solution_counts", 3);
  f.n_unknowns = n[0];
  f.n_isolated_cells = n[1];
  f.refactorised = n[2] != 0;
  const std::vector<double>& r = in.reals("coupling.solution_sums", 6);
  f.isolated_void_volume = r[0];
  f.net_inflow = r[1];
  f.volume_rate = r[2];
  f.storage_rate = r[3];
  f.isolated_volume_rate = r[4];
  f.mass_balance_error = r[5];
  s.drag_rate = in.real("coupling.drag_rate");
  s.worst_mass_balance = in.real("coupling.worst_mass_balance");
  s.last_solve_step = in.integer("coupling.last_solve_step");
  s.solve_interval = in.integer("coupling.solve_interval");
  const std::vector<std::int64_t>& c = in.integers("coupling.counts", 4);
  s.counts.steps = c[0];
  s.counts.solves = c[1];
  s.counts.remeshes = c[2];
  s.counts.factorisations = c[3];
  const std::vector<std::int64_t>& pending = in.integers("coupling.pending", 3);
  if (pending[0] != 0) {
    s.pending = get_source_reals("pending", in);
    s.pending->step = pending[1];
    s.pending->background = true;
    s.pending_swap_step = pending[2];
  }
  return s;
}

void put_consolidation_record(const ConsolidationRecord& r, io::CheckpointExtras& x) {
  x.reals["consolidation.start"] = {r.height, r.start_time, r.start_top};
  x.integers["consolidation.steps"] = {r.steps};
  x.reals["consolidation.time"] = r.time;
  x.reals["consolidation.settlement"] = r.settlement;
  x.reals["consolidation.top_stress"] = r.top_stress;
  x.reals["consolidation.bottom_stress"] = r.bottom_stress;
  x.reals["consolidation.layer_height"] = r.layer_height;
  std::vector<double> p;
  for (const std::vector<Real>& row : r.layer_pressure) p.insert(p.end(), row.begin(), row.end());
  x.reals["consolidation.layer_pressure"] = p;
}

ConsolidationRecord get_consolidation_record(const ExtrasReader& in) {
  ConsolidationRecord r;
  const std::vector<double>& start = in.reals("consolidation.start", 3);
  r.height = start[0];
  r.start_time = start[1];
  r.start_top = start[2];
  r.steps = in.integer("consolidation.steps");
  r.time = in.reals("consolidation.time");
  const std::size_t n = r.time.size();
  r.settlement = in.reals("consolidation.settlement", n);
  r.top_stress = in.reals("consolidation.top_stress", n);
  r.bottom_stress = in.reals("consolidation.bottom_stress", n);
  r.layer_height = in.reals("consolidation.layer_height");
  const std::size_t L = r.layer_height.size();
  const std::vector<double>& p = in.reals("consolidation.layer_pressure", n * L);
  for (std::size_t i = 0; i < n; ++i)
    r.layer_pressure.emplace_back(p.begin() + static_cast<std::ptrdiff_t>(i * L),
                                  p.begin() + static_cast<std::ptrdiff_t>((i + 1) * L));
  return r;
}

}  // namespace p2f::sim
