#include "pfv/steady_flow.hpp"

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

}  // namespace

struct SteadyFlow::Impl {
  const triangulation::PoreMesh& mesh;
  const PoreGeometry& geometry;
  linalg::SolverParams solver_params;
  std::vector<std::int32_t> pore_of_cell;   // dense pore index per cell
  std::vector<std::uint8_t> pore_walls;     // walls touched by each pore
  std::vector<Link> links;
  std::vector<std::vector<std::int32_t>> adjacency;  // links per pore
  std::unique_ptr<linalg::SpdSolver> solver;
  Real reference_g = 1.0;  // scale of the identity rows (see solve())
  linalg::SparseMatrix matrix;                     // pattern fixed per mesh, values per solve
  std::vector<std::array<Eigen::Index, 4>> link_slots;  // value index of (a,a) (b,b) (a,b) (b,a)
  std::vector<Eigen::Index> diagonal_slot;          // value index of (q,q)

  void build_pattern();

  Impl(const triangulation::PoreMesh& m, const PoreGeometry& g, const linalg::SolverParams& p);
  std::vector<std::int32_t> imposed_face(const BoundaryConditions& bc) const;
  std::vector<std::uint8_t> connected(const std::vector<std::int32_t>& face) const;
};

SteadyFlow::Impl::Impl(const triangulation::PoreMesh& m, const PoreGeometry& g,
                       const linalg::SolverParams& p)
    : mesh(m), geometry(g), solver_params(p) {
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
std::vector<std::int32_t> SteadyFlow::Impl::imposed_face(const BoundaryConditions& bc) const {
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
std::vector<std::uint8_t> SteadyFlow::Impl::connected(const std::vector<std::int32_t>& face) const {
  std::vector<std::uint8_t> seen(face.size(), 0);
  std::deque<std::int32_t> queue;
  for (std::size_t q = 0; q < face.size(); ++q)
    if (face[q] != not_imposed) {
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

void SteadyFlow::Impl::build_pattern() {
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

SteadyFlow::SteadyFlow(const triangulation::PoreMesh& mesh, const PoreGeometry& geometry,
                       const linalg::SolverParams& solver)
    : impl_(std::make_unique<Impl>(mesh, geometry, solver)) {
  impl_->build_pattern();
}

SteadyFlow::~SteadyFlow() = default;

std::int64_t SteadyFlow::n_pores() const { return static_cast<std::int64_t>(impl_->pore_walls.size()); }

FlowSolution SteadyFlow::solve(const BoundaryConditions& bc) {
  Impl& m = *impl_;
  bool any = false;
  for (const auto& f : bc) any |= f.imposed_pressure;
  if (!any) throw RunError("steady flow: no face has an imposed pressure; the pressure is undefined");
  Stopwatch clock;
  const std::vector<std::int32_t> face = m.imposed_face(bc);
  const std::vector<std::uint8_t> reached = m.connected(face);
  const std::size_t P = face.size();
  auto is_unknown = [&](std::int32_t q) { return face[static_cast<std::size_t>(q)] == not_imposed && reached[static_cast<std::size_t>(q)]; };
  auto fixed_pressure = [&](std::int32_t q) {
    const std::int32_t f = face[static_cast<std::size_t>(q)];
    return f == not_imposed ? 0.0 : bc[static_cast<std::size_t>(f)].pressure;
  };

  // Values on the pattern built once per mesh (all link entries and all diagonals).
  linalg::SparseMatrix& A = m.matrix;
  double* value = A.valuePtr();
  std::fill(value, value + A.nonZeros(), 0.0);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(P));
  for (std::size_t li = 0; li < m.links.size(); ++li) {
    const Link& l = m.links[li];
    const auto& at = m.link_slots[li];
    const bool ua = is_unknown(l.a), ub = is_unknown(l.b);
    if (ua && ub) {
      value[at[2]] -= l.g;
      value[at[3]] -= l.g;
    }
    if (ua) value[at[0]] += l.g;
    if (ub) value[at[1]] += l.g;
    if (ua && !ub) rhs[l.a] += l.g * fixed_pressure(l.b);
    if (ub && !ua) rhs[l.b] += l.g * fixed_pressure(l.a);
  }
  for (std::size_t q = 0; q < P; ++q) {
    const auto qi = static_cast<std::int32_t>(q);
    if (is_unknown(qi)) continue;
    value[m.diagonal_slot[q]] += m.reference_g;
    rhs[qi] = m.reference_g * fixed_pressure(qi);
  }
  const double assemble_s = clock.seconds();

  if (!m.solver) {
    m.solver = linalg::SpdSolver::create(m.solver_params, static_cast<std::int64_t>(P));
    if (Status s = m.solver->analyse(A); !s.ok()) throw RunError("steady flow: pressure system: " + s.message);
  }
  if (Status s = m.solver->factorise(A); !s.ok()) throw RunError("steady flow: pressure system: " + s.message);
  Eigen::VectorXd p;
  if (Status s = m.solver->solve(rhs, p); !s.ok()) throw RunError("steady flow: pressure system: " + s.message);

  clock.restart();
  FlowSolution out;
  out.assemble_s = assemble_s;
  out.solver = m.solver->report();
  out.n_unknowns = static_cast<std::int64_t>(P);
  const std::size_t n = m.mesh.n_cells();
  out.cell_pressure.resize(n);
  out.isolated.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::int32_t q = m.pore_of_cell[k];
    const bool iso = !reached[static_cast<std::size_t>(q)];
    out.isolated[k] = iso ? 1 : 0;
    out.cell_pressure[k] = iso ? 0.0 : p[q];
    if (iso) {
      ++out.n_isolated_cells;
      out.isolated_void_volume += m.geometry.void_volume[k];
    }
  }
  out.throat_flux.resize(m.geometry.throats.size());
  for (std::size_t t = 0; t < m.geometry.throats.size(); ++t) {
    const Throat& th = m.geometry.throats[t];
    out.throat_flux[t] = th.conductance * (out.cell_pressure[static_cast<std::size_t>(th.cell_a)] -
                                           out.cell_pressure[static_cast<std::size_t>(th.cell_b)]);
  }
  for (const Link& l : m.links) {
    const std::int32_t fa = face[static_cast<std::size_t>(l.a)], fb = face[static_cast<std::size_t>(l.b)];
    if (fa == fb) continue;
    const double q_ab = l.g * (p[l.a] - p[l.b]);
    if (fa != not_imposed) out.face_inflow[static_cast<std::size_t>(fa)] += q_ab;
    if (fb != not_imposed) out.face_inflow[static_cast<std::size_t>(fb)] -= q_ab;
  }
  if (!p.allFinite()) throw RunError("steady flow: the pressure solution is not finite");
  out.flux_s = clock.seconds();
  return out;
}

}  // namespace p2f::pfv
