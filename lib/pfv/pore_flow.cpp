#include "pfv/pore_flow.hpp"

#include "core/error.hpp"
#include "core/timer.hpp"

#include <Eigen/SparseCore>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <array>
#include <deque>

namespace p2f::pfv {

namespace {

/// A conductive link between two different pores.
struct Link {
  std::int32_t a, b;
  Real g;
};

constexpr std::int32_t not_imposed = -1;

/// Whether every entry is finite, in one vectorised pass (Eigen's allFinite() stops at the
/// first bad entry, which keeps its loop scalar): x * 0 is 0 for a finite x, NaN otherwise.
bool all_finite(const Eigen::VectorXd& x) {
  Real sum = 0.0;
  const Real* v = x.data();
#pragma omp simd reduction(+ : sum)
  for (Eigen::Index i = 0; i < x.size(); ++i) sum += v[i] * 0.0;
  return sum == 0.0;
}

}  // namespace

namespace {

/// What one mesh fixes for every solve on it: the pores (cells merged where their power centres
/// coincide), the links between them and the walls each touches, the matrix pattern with the
/// value slots of every link and diagonal, and the solver with its analysis (ordering and
/// symbolic factorisation) of that pattern.
struct MeshSystem {
  MeshSystem(const triangulation::PoreMesh& m, const PoreGeometry& g, const linalg::SolverParams& p)
      : mesh(m), geometry(g), solver_params(p) {}

  const triangulation::PoreMesh& mesh;
  const PoreGeometry& geometry;
  linalg::SolverParams solver_params;
  std::vector<std::int32_t> pore_of_cell;   // dense pore index per cell
  bool pores_are_cells = false;             // pore_of_cell[k] == k: no merged cells
  std::vector<std::uint8_t> pore_walls;     // walls touched by each pore
  std::vector<Link> links;
  std::vector<std::vector<std::int32_t>> adjacency;  // links per pore
  std::unique_ptr<linalg::SpdSolver> solver;
  Real reference_g = 1.0;  // scale of the identity rows (see solve())
  linalg::SparseMatrix matrix;                     // pattern fixed per mesh, values per solve
  std::vector<std::array<Eigen::Index, 4>> link_slots;  // value index of (a,a) (b,b) (a,b) (b,a)
  std::vector<Eigen::Index> diagonal_slot;          // value index of (q,q)

  void build_pattern();
  std::vector<std::int32_t> imposed_face(const BoundaryConditions& bc) const;
  /// Pores that are unknowns: reachable through conductive links from an imposed pressure or
  /// from a pore with storage (either makes their cluster's system positive definite).
  std::vector<std::uint8_t> connected(const std::vector<std::int32_t>& face, const std::vector<Real>& storage) const;
};

/// What one set of boundary conditions (and a step's storage) fixes on a mesh, reused while
/// they stay: the face each pore takes its pressure from, the unknowns, the storage, the state of
/// the last factorisation and the last solution (warm start), the links split into inner and
/// face links, the imposed pressures, the isolated cells; and the work vectors of a solve.
struct ConditionState {
  std::vector<std::int32_t> pore_face;  // face whose pressure each pore takes, or not_imposed
  std::vector<std::uint8_t> reached;
  std::vector<Real> storage;  // beta / dt per pore [m^3/(Pa s)]
  bool factorised = false;
  std::array<bool, triangulation::n_walls> factorised_imposed{};
  Real factorised_storage = 0.0;
  Eigen::VectorXd pressure;
  // The conditions pore_face was computed for, whether each pore is an unknown, and work
  // vectors: a step's solve with unchanged conditions recomputes none of them.
  BoundaryConditions face_bc{};
  bool have_face = false;
  std::vector<std::uint8_t> unknown;
  std::vector<Real> pore_rate, base;
  Eigen::VectorXd rhs, with_base;
  // What the unknowns and the face conditions fix for every step that keeps them (set_links()):
  // the links between two unknowns (a, b, g apart: the flux loop of every solve), the links
  // through which the faces exchange flow, the imposed pressures, the isolated cells.
  struct FaceLink {
    std::int32_t a, b, face_a, face_b;  // face_a: the face whose flow a imposed side a carries, or not_imposed
    Real g;
  };
  std::vector<std::int32_t> inner_a, inner_b;
  std::vector<Real> inner_g;
  std::vector<FaceLink> face_links;
  std::vector<Real> fixed;  // imposed pressure per pore (0 elsewhere)
  bool any_fixed = false;
  std::vector<std::uint8_t> cell_isolated;
  std::int64_t n_isolated_cells = 0;
  Real isolated_void_volume = 0.0;
};

}  // namespace

/// The per-mesh system and the per-conditions state, and the steps of a solve on them.
struct PoreFlow::Impl : MeshSystem, ConditionState {
  Impl(const triangulation::PoreMesh& m, const PoreGeometry& g, const linalg::SolverParams& p);
  void set_links(const BoundaryConditions& bc);

  // The seams of one solve (PoreFlow::solve()): which system, its right-hand side and matrix,
  // the solve, the cell pressures and fluxes, the face flows and the mass balance.
  struct System {
    std::array<bool, triangulation::n_walls> imposed{};  ///< Faces with an imposed pressure.
    Real storage_scale = 0.0;  ///< 1 / (K_f dt) of a compressible fluid, else 0.
    bool same_system = false;  ///< The factorised matrix is still this call's.
  };
  bool is_unknown(std::int32_t q) const { return unknown[static_cast<std::size_t>(q)] != 0; }
  /// The unknowns, storage coefficients and links for `bc` and `terms` (reused while unchanged).
  System prepare_unknowns(const BoundaryConditions& bc, const TransientTerms& terms);
  /// The pores' volume rates, the base pressures and rhs; true when some base pressure is not 0.
  bool assemble_rhs(const TransientTerms& terms, FlowSolution& out);
  /// The matrix values on the pattern.
  void assemble_matrix();
  /// Analysis (once), factorisation (when the system changed) and solve into `pressure`.
  void solve_system(const System& sys, FlowSolution& out);
  /// Cell pressures from the pore pressures `p`, and the throat fluxes when asked.
  void recover(const Eigen::VectorXd& p, bool throat_fluxes, FlowSolution& out) const;
  /// Face flows and the relative mass balance of the unknowns.
  void balance(const Eigen::VectorXd& p, bool compressible, FlowSolution& out) const;
};

void PoreFlow::Impl::set_links(const BoundaryConditions& bc) {
  inner_a.clear();
  inner_b.clear();
  inner_g.clear();
  face_links.clear();
  for (const Link& l : links) {
    const bool ua = unknown[static_cast<std::size_t>(l.a)] != 0, ub = unknown[static_cast<std::size_t>(l.b)] != 0;
    const std::int32_t fa = pore_face[static_cast<std::size_t>(l.a)], fb = pore_face[static_cast<std::size_t>(l.b)];
    if (ua && ub) {
      inner_a.push_back(l.a);
      inner_b.push_back(l.b);
      inner_g.push_back(l.g);
      continue;
    }
    // From an imposed pore to an unknown, or between two faces (a pore of each face side by
    // side, in a sample a few pores thick).
    if (!ua && !ub && (fa == fb || fa == not_imposed || fb == not_imposed)) continue;
    face_links.push_back({l.a, l.b, ua ? not_imposed : fa, ub ? not_imposed : fb, l.g});
  }
  const std::size_t P = pore_walls.size();
  fixed.assign(P, 0.0);
  any_fixed = false;
  for (std::size_t q = 0; q < P; ++q) {
    const std::int32_t f = pore_face[q];
    fixed[q] = f == not_imposed ? 0.0 : bc[static_cast<std::size_t>(f)].pressure;
    any_fixed |= fixed[q] != 0;
  }
  const std::size_t n = mesh.n_cells();
  cell_isolated.resize(n);
  n_isolated_cells = 0;
  isolated_void_volume = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const bool iso = !reached[static_cast<std::size_t>(pore_of_cell[k])];
    cell_isolated[k] = iso ? 1 : 0;
    if (iso) {
      ++n_isolated_cells;
      isolated_void_volume += geometry.void_volume[k];
    }
  }
}

PoreFlow::Impl::Impl(const triangulation::PoreMesh& m, const PoreGeometry& g,
                       const linalg::SolverParams& p)
    : MeshSystem(m, g, p) {
  solver_params.validate();
  const std::size_t n = m.n_cells();
  std::vector<std::int32_t> dense(n, -1);
  pore_of_cell.resize(n);
  std::int32_t next = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const auto root = static_cast<std::size_t>(g.pore_of_cell[k]);
    if (dense[root] < 0) dense[root] = next++;
    pore_of_cell[k] = dense[root];
  }
  pores_are_cells = static_cast<std::size_t>(next) == n;  // dense numbering in cell order: then k -> k
  pore_walls.assign(static_cast<std::size_t>(next), 0);
  for (std::size_t k = 0; k < n; ++k) pore_walls[static_cast<std::size_t>(pore_of_cell[k])] |= m.cell_walls[k];
  adjacency.resize(static_cast<std::size_t>(next));
  for (const Throat& t : g.throats) {
    const std::int32_t a = pore_of_cell[static_cast<std::size_t>(t.cell_a)];
    const std::int32_t b = pore_of_cell[static_cast<std::size_t>(t.cell_b)];
    if (a == b || !(t.conductance > 0)) continue;
    adjacency[static_cast<std::size_t>(a)].push_back(static_cast<std::int32_t>(links.size()));
    adjacency[static_cast<std::size_t>(b)].push_back(static_cast<std::int32_t>(links.size()));
    links.push_back({a, b, t.conductance});
  }
  // Identity rows of imposed and isolated pores are scaled by the median conductance, like a
  // typical flow row: the mean would be dominated by a few huge throats, and the identity
  // rows would then dominate ||b||, so that an iterative solver's relative residual would say
  // little about the flow rows, i.e. the mass balance.
  if (!links.empty()) {
    std::vector<Real> gs(links.size());
    for (std::size_t l = 0; l < links.size(); ++l) gs[l] = links[l].g;
    std::nth_element(gs.begin(), gs.begin() + static_cast<std::ptrdiff_t>(gs.size() / 2), gs.end());
    reference_g = gs[gs.size() / 2];
  }
}

/// For each pore, the face whose pressure it takes, or not_imposed.
std::vector<std::int32_t> MeshSystem::imposed_face(const BoundaryConditions& bc) const {
  std::vector<std::int32_t> face(pore_walls.size(), not_imposed);
  for (std::size_t q = 0; q < pore_walls.size(); ++q) {
    for (int w = 0; w < triangulation::n_walls; ++w) {
      if (!(pore_walls[q] & (1u << w)) || !bc[static_cast<std::size_t>(w)].imposed_pressure) continue;
      if (face[q] != not_imposed && bc[static_cast<std::size_t>(face[q])].pressure != bc[static_cast<std::size_t>(w)].pressure)
        throw RunError(fmt::format("steady flow: a pore touches faces {} and {}, which impose different "
                                   "pressures; the box is too thin for this condition",
                                   triangulation::wall_name(face[q]), triangulation::wall_name(w)));
      if (face[q] == not_imposed) face[q] = w;
    }
  }
  return face;
}

/// Pores reachable from an imposed pressure through conductive links.
std::vector<std::uint8_t> MeshSystem::connected(const std::vector<std::int32_t>& face,
                                                   const std::vector<Real>& beta) const {
  std::vector<std::uint8_t> seen(face.size(), 0);
  std::deque<std::int32_t> queue;
  for (std::size_t q = 0; q < face.size(); ++q)
    if (face[q] != not_imposed || beta[q] > 0) {
      seen[q] = 1;
      queue.push_back(static_cast<std::int32_t>(q));
    }
  while (!queue.empty()) {
    const std::int32_t q = queue.front();
    queue.pop_front();
    for (std::int32_t l : adjacency[static_cast<std::size_t>(q)]) {
      const Link& k = links[static_cast<std::size_t>(l)];
      const std::int32_t other = k.a == q ? k.b : k.a;
      if (!seen[static_cast<std::size_t>(other)]) {
        seen[static_cast<std::size_t>(other)] = 1;
        queue.push_back(other);
      }
    }
  }
  return seen;
}

void MeshSystem::build_pattern() {
  const auto P = static_cast<Eigen::Index>(pore_walls.size());
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(4 * links.size() + pore_walls.size());
  for (const Link& l : links) {
    entries.emplace_back(l.a, l.b, 0.0);
    entries.emplace_back(l.b, l.a, 0.0);
    entries.emplace_back(l.a, l.a, 0.0);
    entries.emplace_back(l.b, l.b, 0.0);
  }
  for (Eigen::Index q = 0; q < P; ++q) entries.emplace_back(q, q, 0.0);
  matrix.resize(P, P);
  matrix.setFromTriplets(entries.begin(), entries.end());
  matrix.makeCompressed();
  // Index of entry (row, col) in the compressed column `col` (rows sorted).
  auto slot = [this](Eigen::Index row, Eigen::Index col) {
    const int* first = matrix.innerIndexPtr() + matrix.outerIndexPtr()[col];
    const int* last = matrix.innerIndexPtr() + matrix.outerIndexPtr()[col + 1];
    return static_cast<Eigen::Index>(std::lower_bound(first, last, static_cast<int>(row)) - matrix.innerIndexPtr());
  };
  link_slots.resize(links.size());
  for (std::size_t i = 0; i < links.size(); ++i) {
    const Link& l = links[i];
    link_slots[i] = {slot(l.a, l.a), slot(l.b, l.b), slot(l.a, l.b), slot(l.b, l.a)};
  }
  diagonal_slot.resize(pore_walls.size());
  for (Eigen::Index q = 0; q < P; ++q) diagonal_slot[static_cast<std::size_t>(q)] = slot(q, q);
}

PoreFlow::PoreFlow(const triangulation::PoreMesh& mesh, const PoreGeometry& geometry,
                       const linalg::SolverParams& solver)
    : impl_(std::make_unique<Impl>(mesh, geometry, solver)) {
  impl_->build_pattern();
}

PoreFlow::~PoreFlow() = default;

std::int64_t PoreFlow::n_pores() const { return static_cast<std::int64_t>(impl_->pore_walls.size()); }

std::vector<Real> PoreFlow::warm_start() const {
  return {impl_->pressure.data(), impl_->pressure.data() + impl_->pressure.size()};
}

void PoreFlow::set_warm_start(const std::vector<Real>& x) {
  impl_->pressure = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
}

const std::vector<std::int32_t>& PoreFlow::pore_of_cell() const { return impl_->pore_of_cell; }

FlowSolution PoreFlow::solve(const BoundaryConditions& bc) {
  TransientTerms steady;
  steady.throat_fluxes = true;
  return solve(bc, steady);
}

namespace {

/// Throws RunError when the terms do not fit the mesh or the pressure would be undefined.
void check_terms(const BoundaryConditions& bc, const TransientTerms& terms, std::size_t n) {
  const bool compressible = terms.bulk_modulus > 0;
  if (!terms.volume_rate.empty() && terms.volume_rate.size() != n)
    throw RunError(fmt::format("pore flow: {} volume rates for {} cells", terms.volume_rate.size(), n));
  if (compressible && (!(terms.dt > 0) || terms.previous_pressure.size() != n))
    throw RunError(fmt::format("pore flow: a compressible step needs dt > 0 (got {}) and one previous "
                               "pressure per cell ({} for {} cells)", terms.dt, terms.previous_pressure.size(), n));
  bool any = false;
  for (const auto& f : bc) any |= f.imposed_pressure;
  if (!any && !compressible)
    throw RunError("pore flow: no face has an imposed pressure and the fluid is incompressible; the "
                   "pressure is undefined (drain a face or give the fluid a bulk modulus)");
}

}  // namespace

PoreFlow::Impl::System PoreFlow::Impl::prepare_unknowns(const BoundaryConditions& bc, const TransientTerms& terms) {
  const std::size_t n = mesh.n_cells(), P = pore_walls.size();
  const bool compressible = terms.bulk_modulus > 0;
  // Everything that depends on which faces are imposed, on the storage and on dt only: the
  // unknowns, the storage coefficients and the numeric factorisation. Reused while unchanged.
  System sys;
  for (int w = 0; w < triangulation::n_walls; ++w)
    sys.imposed[static_cast<std::size_t>(w)] = bc[static_cast<std::size_t>(w)].imposed_pressure;
  sys.storage_scale = compressible ? 1.0 / (terms.bulk_modulus * terms.dt) : 0.0;
  sys.same_system = factorised && sys.imposed == factorised_imposed && sys.storage_scale == factorised_storage;
  bool same_faces = have_face;
  for (std::size_t w = 0; w < bc.size() && same_faces; ++w)
    same_faces = bc[w].imposed_pressure == face_bc[w].imposed_pressure && bc[w].pressure == face_bc[w].pressure;
  if (!same_faces) {
    pore_face = imposed_face(bc);  // checks the imposed pressures of this call
    face_bc = bc;
    have_face = true;
  }
  if (!sys.same_system) {
    storage.assign(P, 0.0);
    if (compressible) {
      for (std::size_t k = 0; k < n; ++k) storage[static_cast<std::size_t>(pore_of_cell[k])] += geometry.void_volume[k];
      for (Real& b : storage) b = b > 0 ? b * sys.storage_scale : 0.0;
    }
    reached = connected(pore_face, storage);
  }
  if (!sys.same_system || !same_faces) {
    unknown.resize(P);
    for (std::size_t q = 0; q < P; ++q) unknown[q] = pore_face[q] == not_imposed && reached[q];
    set_links(bc);
  }
  return sys;
}

bool PoreFlow::Impl::assemble_rhs(const TransientTerms& terms, FlowSolution& out) {
  const std::size_t n = mesh.n_cells(), P = pore_walls.size();
  const bool compressible = terms.bulk_modulus > 0;
  // The unknowns are x = p - base: base is the imposed pressure of imposed pores, the previous
  // pressure of unknown pores of a compressible fluid (x is then the increment, which the
  // storage term sees without cancellation), 0 otherwise. Identity rows get x = 0.
  if (terms.volume_rate.empty()) {
    pore_rate.assign(P, 0.0);
  } else if (pores_are_cells) {
    pore_rate.assign(terms.volume_rate.begin(), terms.volume_rate.end());
  } else {
    pore_rate.assign(P, 0.0);
    Real* rate = pore_rate.data();
    const std::int32_t* pore = pore_of_cell.data();
    for (std::size_t k = 0; k < n; ++k) rate[pore[k]] += terms.volume_rate[k];
  }
  bool any_base = any_fixed;
  if (compressible) {  // a pore's cells share one pressure: take its first cell's
    base = fixed;
    for (std::size_t k = n; k-- > 0;) {
      const auto q = static_cast<std::size_t>(pore_of_cell[k]);
      if (is_unknown(static_cast<std::int32_t>(q))) {
        base[q] = terms.previous_pressure[k];
        any_base |= base[q] != 0;
      }
    }
  }
  const std::vector<Real>& b = compressible ? base : fixed;
  rhs.setZero(static_cast<Eigen::Index>(P));
  Real isolated_rate = 0.0;
  for (std::size_t q = 0; q < P; ++q) {
    if (is_unknown(static_cast<std::int32_t>(q))) rhs[static_cast<Eigen::Index>(q)] = -pore_rate[q];
    else if (pore_face[q] == not_imposed) isolated_rate += pore_rate[q];
  }
  out.isolated_volume_rate = isolated_rate;
  if (any_base)  // all base 0: no drops
  for (const Link& l : links) {
    const bool ua = is_unknown(l.a), ub = is_unknown(l.b);
    const Real drop = l.g * (b[static_cast<std::size_t>(l.a)] - b[static_cast<std::size_t>(l.b)]);
    if (drop == 0) continue;
    if (ua) rhs[l.a] -= drop;
    if (ub) rhs[l.b] += drop;
  }
  return any_base;
}

void PoreFlow::Impl::assemble_matrix() {
  // Values on the pattern built once per mesh (all link entries and all diagonals).
  double* value = matrix.valuePtr();
  std::fill(value, value + matrix.nonZeros(), 0.0);
  for (std::size_t li = 0; li < links.size(); ++li) {
    const Link& l = links[li];
    const auto& at = link_slots[li];
    const bool ua = is_unknown(l.a), ub = is_unknown(l.b);
    if (ua && ub) {
      value[at[2]] -= l.g;
      value[at[3]] -= l.g;
    }
    if (ua) value[at[0]] += l.g;
    if (ub) value[at[1]] += l.g;
  }
  for (std::size_t q = 0; q < pore_walls.size(); ++q)
    value[diagonal_slot[q]] += is_unknown(static_cast<std::int32_t>(q)) ? storage[q] : reference_g;
}

void PoreFlow::Impl::solve_system(const System& sys, FlowSolution& out) {
  if (!solver) {
    solver = linalg::SpdSolver::create(solver_params, static_cast<std::int64_t>(pore_walls.size()));
    if (Status s = solver->analyse(matrix); !s.ok()) throw RunError("pore flow: pressure system: " + s.message);
  }
  if (!sys.same_system) {
    factorised = false;
    if (Status s = solver->factorise(matrix); !s.ok()) throw RunError("pore flow: pressure system: " + s.message);
    factorised = true;
    factorised_imposed = sys.imposed;
    factorised_storage = sys.storage_scale;
    out.refactorised = true;
  }
  // pressure: the last solution, the warm start of an iterative backend
  if (Status s = solver->solve(rhs, pressure); !s.ok()) throw RunError("pore flow: pressure system: " + s.message);
  if (!all_finite(pressure)) throw RunError("pore flow: the pressure solution is not finite");
}

void PoreFlow::Impl::recover(const Eigen::VectorXd& p, bool throat_fluxes, FlowSolution& out) const {
  const std::size_t n = mesh.n_cells();
  out.solver = solver->report();
  out.n_unknowns = static_cast<std::int64_t>(pore_walls.size());
  out.cell_pressure.resize(n);
  out.isolated = cell_isolated;
  out.n_isolated_cells = n_isolated_cells;
  out.isolated_void_volume = isolated_void_volume;
  if (pores_are_cells && n_isolated_cells == 0) {
    std::copy(p.data(), p.data() + n, out.cell_pressure.data());
  } else {
    Real* cp = out.cell_pressure.data();
    const std::uint8_t* isolated = cell_isolated.data();
    const std::int32_t* pore = pore_of_cell.data();
    for (std::size_t k = 0; k < n; ++k) cp[k] = isolated[k] ? 0.0 : p[pore[k]];
  }
  if (throat_fluxes) {
    out.throat_flux.resize(geometry.throats.size());
    for (std::size_t t = 0; t < geometry.throats.size(); ++t) {
      const Throat& th = geometry.throats[t];
      out.throat_flux[t] = th.conductance * (out.cell_pressure[static_cast<std::size_t>(th.cell_a)] -
                                             out.cell_pressure[static_cast<std::size_t>(th.cell_b)]);
    }
  }
}

void PoreFlow::Impl::balance(const Eigen::VectorXd& p, bool compressible, FlowSolution& out) const {
  const std::size_t P = pore_walls.size();
  const Eigen::VectorXd& x = pressure;
  // Face flows and the mass balance of the unknowns. The scale of the balance is the total
  // flow through the links and faces of the unknowns (each counted once) plus the sources.
  Real scale = 0.0;
  {
    // Four partial sums: one would chain every addition on the last (the loop's whole cost).
    Real part[4] = {0.0, 0.0, 0.0, 0.0};
    const std::size_t n_links = inner_g.size();
    std::size_t i = 0;
    for (; i + 4 <= n_links; i += 4)
      for (std::size_t j = 0; j < 4; ++j)
        part[j] += std::abs(inner_g[i + j] * (p[inner_a[i + j]] - p[inner_b[i + j]]));
    for (; i < n_links; ++i) part[0] += std::abs(inner_g[i] * (p[inner_a[i]] - p[inner_b[i]]));
    scale = (part[0] + part[1]) + (part[2] + part[3]);
  }
  for (const FaceLink& l : face_links) {
    const double q_ab = l.g * (p[l.a] - p[l.b]);
    scale += std::abs(q_ab);
    if (l.face_a != not_imposed) out.face_inflow[static_cast<std::size_t>(l.face_a)] += q_ab;
    if (l.face_b != not_imposed) out.face_inflow[static_cast<std::size_t>(l.face_b)] -= q_ab;
  }
  Real volume_rate = 0.0, storage_rate = 0.0;  // locals: sums into `out` would go through memory
  for (std::size_t q = 0; q < P; ++q) {
    if (!is_unknown(static_cast<std::int32_t>(q))) continue;
    volume_rate += pore_rate[q];
    scale += std::abs(pore_rate[q]);
    if (compressible) {
      const Real s = storage[q] * x[static_cast<Eigen::Index>(q)];
      storage_rate += s;
      scale += std::abs(s);
    }
  }
  out.volume_rate = volume_rate;
  out.storage_rate = storage_rate;
  for (Real q : out.face_inflow) out.net_inflow += q;
  out.mass_balance_error = scale > 0 ? std::abs(out.net_inflow - out.volume_rate - out.storage_rate) / scale : 0.0;
}

FlowSolution PoreFlow::solve(const BoundaryConditions& bc, const TransientTerms& terms) {
  Impl& m = *impl_;
  check_terms(bc, terms, m.mesh.n_cells());
  const bool compressible = terms.bulk_modulus > 0;
  Stopwatch clock;
  const Impl::System sys = m.prepare_unknowns(bc, terms);
  FlowSolution out;
  const bool any_base = m.assemble_rhs(terms, out);
  if (!sys.same_system) m.assemble_matrix();
  out.assemble_s = clock.seconds();
  m.solve_system(sys, out);
  const std::vector<Real>& base = compressible ? m.base : m.fixed;
  const Eigen::VectorXd& x = m.pressure;
  if (any_base) {
    m.with_base.resize(x.size());
    for (std::size_t q = 0; q < base.size(); ++q)
      m.with_base[static_cast<Eigen::Index>(q)] = x[static_cast<Eigen::Index>(q)] + base[q];
  }
  const Eigen::VectorXd& p = any_base ? m.with_base : x;
  clock.restart();
  m.recover(p, terms.throat_fluxes, out);
  m.balance(p, compressible, out);
  out.flux_s = clock.seconds();
  return out;
}

}  // namespace p2f::pfv
