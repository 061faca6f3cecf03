/// \file The one translation unit that includes Palabos (AGPL-3.0, Debian's libplb-dev): the
/// lattice, the TRT Stokes collision, the mirror faces and the flux reductions behind
/// lbm::solve_stokes (model in stokes_solver.hpp and docs/lbm.md).

// Palabos 1.5's umbrella header pulls in multiGrid/coarseGridProcessors3D.hh, which GCC 12
// rejects; nothing here uses multi-grid, so its include guard is predefined.
#define COARSE_GRID_PROCESSORS_3D_HH
#include <palabos3D.h>
#include <palabos3D.hh>

#include "lbm/stokes_solver.hpp"

#include "core/error.hpp"
#include "core/timer.hpp"

#include <fmt/format.h>
#include <mpi.h>

#include <cmath>
#include <cstdlib>
#include <memory>

namespace p2f::lbm {
namespace {

using T = double;
#define P2F_DESCRIPTOR plb::descriptors::D3Q19Descriptor
using Desc = P2F_DESCRIPTOR<T>;
constexpr int q = Desc::q;        // 19
constexpr int half = Desc::q / 2; // population i + half is opposite to i (i = 1..half)

/// TRT collision with the linear equilibrium f_eq_i = t_i (rho + 3 c_i . j) and a body force by
/// Guo's scheme: j = sum f_i c_i + F/2 is the momentum the equilibrium and the reports use.
/// Palabos stores f_i - t_i, so the rest state at rho = 1 is all zeros.
class StokesTrt : public plb::IsoThermalBulkDynamics<T, P2F_DESCRIPTOR> {
 public:
  StokesTrt(T omega_plus, T omega_minus, plb::Array<T, 3> force)
      : plb::IsoThermalBulkDynamics<T, P2F_DESCRIPTOR>(omega_plus), omega_minus_(omega_minus), force_(force) {}
  explicit StokesTrt(plb::HierarchicUnserializer& u)
      : plb::IsoThermalBulkDynamics<T, P2F_DESCRIPTOR>(T()) {
    unserialize(u);
  }
  StokesTrt* clone() const override { return new StokesTrt(*this); }
  int getId() const override { return id; }

  void serialize(plb::HierarchicSerializer& s) const override {
    plb::IsoThermalBulkDynamics<T, P2F_DESCRIPTOR>::serialize(s);
    s.addValue(omega_minus_);
    for (int d = 0; d < 3; ++d) s.addValue(force_[d]);
  }
  void unserialize(plb::HierarchicUnserializer& u) override {
    plb::IsoThermalBulkDynamics<T, P2F_DESCRIPTOR>::unserialize(u);
    u.readValue(omega_minus_);
    for (int d = 0; d < 3; ++d) u.readValue(force_[d]);
  }

  void collide(plb::Cell<T, P2F_DESCRIPTOR>& cell, plb::BlockStatistics&) override {
    T rho_bar = 0;
    plb::Array<T, 3> j(0, 0, 0);
    for (int i = 0; i < q; ++i) {
      rho_bar += cell[i];
      for (int d = 0; d < 3; ++d) j[d] += cell[i] * Desc::c[i][d];
    }
    for (int d = 0; d < 3; ++d) j[d] += 0.5 * force_[d];
    relax(cell, rho_bar, j);
  }

  void collideExternal(plb::Cell<T, P2F_DESCRIPTOR>& cell, T rho_bar, plb::Array<T, 3> const& j, T,
                       plb::BlockStatistics&) override {
    relax(cell, rho_bar, j);
  }

  T computeEquilibrium(plb::plint i, T rho_bar, plb::Array<T, 3> const& j, T, T = T()) const override {
    T cj = 0;
    for (int d = 0; d < 3; ++d) cj += Desc::c[i][d] * j[d];
    return Desc::t[i] * (rho_bar + Desc::invCs2 * cj);
  }

  void computeVelocity(plb::Cell<T, P2F_DESCRIPTOR> const& cell, plb::Array<T, 3>& u) const override {
    u = momentum(cell, force_);
  }

  static plb::Array<T, 3> momentum(plb::Cell<T, P2F_DESCRIPTOR> const& cell, const plb::Array<T, 3>& force) {
    plb::Array<T, 3> j(0.5 * force[0], 0.5 * force[1], 0.5 * force[2]);
    for (int i = 0; i < q; ++i)
      for (int d = 0; d < 3; ++d) j[d] += cell[i] * Desc::c[i][d];
    return j;
  }
  const plb::Array<T, 3>& force() const { return force_; }

  static int id;

 private:
  void relax(plb::Cell<T, P2F_DESCRIPTOR>& cell, T rho_bar, plb::Array<T, 3> const& j) const {
    const T sp = this->getOmega();
    const T sm = omega_minus_;
    cell[0] -= sp * (cell[0] - Desc::t[0] * rho_bar);
    for (int i = 1; i <= half; ++i) {
      const int o = i + half;
      T cj = 0, cf = 0;
      for (int d = 0; d < 3; ++d) {
        cj += Desc::c[i][d] * j[d];
        cf += Desc::c[i][d] * force_[d];
      }
      const T f_plus = 0.5 * (cell[i] + cell[o]);
      const T f_minus = 0.5 * (cell[i] - cell[o]);
      const T e_plus = Desc::t[i] * rho_bar;
      const T e_minus = Desc::t[i] * Desc::invCs2 * cj;
      const T source = (1 - 0.5 * sm) * Desc::t[i] * Desc::invCs2 * cf;
      const T sym = sp * (f_plus - e_plus);
      const T anti = sm * (f_minus - e_minus);
      cell[i] += -sym - anti + source;
      cell[o] += -sym + anti - source;
    }
  }

  T omega_minus_ = 1;
  plb::Array<T, 3> force_{0, 0, 0};
};

int StokesTrt::id = plb::meta::registerGeneralDynamics<T, P2F_DESCRIPTOR, StokesTrt>("p2f_StokesTrt");

/// How lattice coordinates relate to grid nodes: along a periodic axis the lattice is the grid;
/// along the others it has a ghost layer at 0 and n + 1 (grid node i is lattice node i + 1).
struct Layout {
  std::array<plb::plint, 3> n{};       // grid nodes per axis
  std::array<bool, 3> ghost{};         // has ghost layers
  std::array<Face, 3> faces{};
  int flow_axis = 2;
  plb::plint lattice_size(int a) const { return n[a] + (ghost[a] ? 2 : 0); }
  plb::plint first(int a) const { return ghost[a] ? 1 : 0; }   // first interior lattice index
  plb::plint last(int a) const { return first(a) + n[a] - 1; }
  plb::Box3D interior() const { return {first(0), last(0), first(1), last(1), first(2), last(2)}; }
};

/// Populations with one component reflected, for each set of reflected axes (bit a = axis a).
struct Reflections {
  std::array<std::array<int, q>, 8> of{};
  Reflections() {
    for (int mask = 0; mask < 8; ++mask)
      for (int i = 0; i < q; ++i) {
        int c[3];
        for (int d = 0; d < 3; ++d) c[d] = (mask >> d & 1) ? -Desc::c[i][d] : Desc::c[i][d];
        for (int k = 0; k < q; ++k)
          if (Desc::c[k][0] == c[0] && Desc::c[k][1] == c[1] && Desc::c[k][2] == c[2]) of[mask][i] = k;
      }
  }
};

/// After streaming, on the interior nodes next to a slip or flow face: each population that
/// came from outside the box is replaced by the one its mirror image sends (stokes_solver.hpp).
/// That population left the folded source node one step ago and now sits in the ghost node
/// next to this one (the node shifted across each folded face), under the reflected index.
class MirrorFaces : public plb::BoxProcessingFunctional3D_L<T, P2F_DESCRIPTOR> {
 public:
  explicit MirrorFaces(const Layout& layout) : layout_(layout) {}
  MirrorFaces* clone() const override { return new MirrorFaces(*this); }
  void getTypeOfModification(std::vector<plb::modif::ModifT>& modified) const override {
    modified[0] = plb::modif::staticVariables;
  }
  void process(plb::Box3D domain, plb::BlockLattice3D<T, P2F_DESCRIPTOR>& lattice) override {
    static const Reflections reflect;
    const plb::Dot3D at = lattice.getLocation();
    int mirror_mask = 0;
    for (int a = 0; a < 3; ++a)
      if (layout_.ghost[a] && (layout_.faces[a] == Face::slip || layout_.faces[a] == Face::flow)) mirror_mask |= 1 << a;
    for (plb::plint x = domain.x0; x <= domain.x1; ++x)
      for (plb::plint y = domain.y0; y <= domain.y1; ++y)
        for (plb::plint z = domain.z0; z <= domain.z1; ++z) {
          const plb::plint g[3] = {x + at.x, y + at.y, z + at.z};
          plb::Cell<T, P2F_DESCRIPTOR>& cell = lattice.get(x, y, z);
          for (int i = 1; i < q; ++i) {
            int folded = 0;
            for (int a = 0; a < 3; ++a) {
              if (!(mirror_mask >> a & 1)) continue;
              const plb::plint src = g[a] - Desc::c[i][a];
              if (src < layout_.first(a) || src > layout_.last(a)) folded |= 1 << a;
            }
            if (!folded) continue;
            plb::plint p[3] = {x, y, z};
            for (int a = 0; a < 3; ++a)
              if (folded >> a & 1) p[a] -= Desc::c[i][a];
            const T value = lattice.get(p[0], p[1], p[2])[reflect.of[folded][i]];
            cell[i] = (folded >> layout_.flow_axis & 1) ? -value : value;
          }
        }
  }

 private:
  Layout layout_;
};

/// Solid grid nodes become bounce-back nodes.
class AssignSolids : public plb::BoxProcessingFunctional3D_L<T, P2F_DESCRIPTOR> {
 public:
  AssignSolids(const VoxelGrid* grid, const Layout& layout) : grid_(grid), layout_(layout) {}
  AssignSolids* clone() const override { return new AssignSolids(*this); }
  plb::BlockDomain::DomainT appliesTo() const override { return plb::BlockDomain::bulkAndEnvelope; }
  void getTypeOfModification(std::vector<plb::modif::ModifT>& modified) const override {
    modified[0] = plb::modif::dataStructure;
  }
  void process(plb::Box3D domain, plb::BlockLattice3D<T, P2F_DESCRIPTOR>& lattice) override {
    const plb::Dot3D at = lattice.getLocation();
    for (plb::plint x = domain.x0; x <= domain.x1; ++x)
      for (plb::plint y = domain.y0; y <= domain.y1; ++y)
        for (plb::plint z = domain.z0; z <= domain.z1; ++z) {
          std::int64_t node[3];
          const plb::plint g[3] = {x + at.x, y + at.y, z + at.z};
          bool inside = true;
          for (int a = 0; a < 3; ++a) {
            node[a] = g[a] - layout_.first(a);
            // A periodic envelope holds the images of the nodes across the face.
            if (!layout_.ghost[a]) node[a] = ((node[a] % layout_.n[a]) + layout_.n[a]) % layout_.n[a];
            if (node[a] < 0 || node[a] >= layout_.n[a]) inside = false;
          }
          if (inside && grid_->solid[static_cast<std::size_t>(grid_->index(node[0], node[1], node[2]))])
            lattice.attributeDynamics(x, y, z, new plb::BounceBack<T, P2F_DESCRIPTOR>(1.));
        }
  }

 private:
  const VoxelGrid* grid_;
  Layout layout_;
};

/// The fluid at rest: j = sum f c + F/2 = 0, i.e. f_i - t_i = -3 t_i c_i . F / 2. A fluid node
/// whose every link along the force ends on a solid node (a one-node gap across the flow)
/// exchanges that momentum with walls only: j_z -> -(j_z + F) each step, an undamped
/// oscillation about j = 0 that a start from f_i = t_i would leave at amplitude F/2 for ever.
class StartAtRest : public plb::BoxProcessingFunctional3D_L<T, P2F_DESCRIPTOR> {
 public:
  StartAtRest* clone() const override { return new StartAtRest(*this); }
  plb::BlockDomain::DomainT appliesTo() const override { return plb::BlockDomain::bulkAndEnvelope; }
  void getTypeOfModification(std::vector<plb::modif::ModifT>& modified) const override {
    modified[0] = plb::modif::staticVariables;
  }
  void process(plb::Box3D domain, plb::BlockLattice3D<T, P2F_DESCRIPTOR>& lattice) override {
    for (plb::plint x = domain.x0; x <= domain.x1; ++x)
      for (plb::plint y = domain.y0; y <= domain.y1; ++y)
        for (plb::plint z = domain.z0; z <= domain.z1; ++z) {
          auto& cell = lattice.get(x, y, z);
          if (cell.getDynamics().getId() != StokesTrt::id) continue;
          const auto& force = static_cast<const StokesTrt&>(cell.getDynamics()).force();
          for (int i = 0; i < q; ++i) {
            T cf = 0;
            for (int d = 0; d < 3; ++d) cf += Desc::c[i][d] * force[d];
            cell[i] = -0.5 * Desc::invCs2 * Desc::t[i] * cf;
          }
        }
  }
};

/// Sum of the momentum component along `axis` over the fluid nodes of a box, and their count.
class MomentumSum : public plb::ReductiveBoxProcessingFunctional3D_L<T, P2F_DESCRIPTOR> {
 public:
  explicit MomentumSum(int axis) : axis_(axis), sum_(this->getStatistics().subscribeSum()) {}
  MomentumSum* clone() const override { return new MomentumSum(*this); }
  void getTypeOfModification(std::vector<plb::modif::ModifT>& modified) const override {
    modified[0] = plb::modif::nothing;
  }
  void process(plb::Box3D domain, plb::BlockLattice3D<T, P2F_DESCRIPTOR>& lattice) override {
    T sum = 0;
    for (plb::plint x = domain.x0; x <= domain.x1; ++x)
      for (plb::plint y = domain.y0; y <= domain.y1; ++y)
        for (plb::plint z = domain.z0; z <= domain.z1; ++z) {
          const auto& cell = lattice.get(x, y, z);
          if (cell.getDynamics().getId() != StokesTrt::id) continue;
          const auto& dyn = static_cast<const StokesTrt&>(cell.getDynamics());
          sum += StokesTrt::momentum(cell, dyn.force())[axis_];
        }
    this->getStatistics().gatherSum(sum_, sum);
  }
  T sum() const { return this->getStatistics().getSum(sum_); }

 private:
  int axis_;
  plb::plint sum_;
};

/// Copies velocity and p' of the fluid nodes into grid-ordered arrays (zero elsewhere).
class CopyFields : public plb::BoxProcessingFunctional3D_L<T, P2F_DESCRIPTOR> {
 public:
  CopyFields(const VoxelGrid* grid, const Layout& layout, std::vector<T>* velocity, std::vector<T>* pressure)
      : grid_(grid), layout_(layout), velocity_(velocity), pressure_(pressure) {}
  CopyFields* clone() const override { return new CopyFields(*this); }
  void getTypeOfModification(std::vector<plb::modif::ModifT>& modified) const override {
    modified[0] = plb::modif::nothing;
  }
  void process(plb::Box3D domain, plb::BlockLattice3D<T, P2F_DESCRIPTOR>& lattice) override {
    const plb::Dot3D at = lattice.getLocation();
    for (plb::plint x = domain.x0; x <= domain.x1; ++x)
      for (plb::plint y = domain.y0; y <= domain.y1; ++y)
        for (plb::plint z = domain.z0; z <= domain.z1; ++z) {
          const auto& cell = lattice.get(x, y, z);
          if (cell.getDynamics().getId() != StokesTrt::id) continue;
          const plb::plint g[3] = {x + at.x, y + at.y, z + at.z};
          const auto k = static_cast<std::size_t>(
              grid_->index(g[0] - layout_.first(0), g[1] - layout_.first(1), g[2] - layout_.first(2)));
          const auto& dyn = static_cast<const StokesTrt&>(cell.getDynamics());
          const plb::Array<T, 3> j = StokesTrt::momentum(cell, dyn.force());
          T rho_bar = 0;
          for (int i = 0; i < q; ++i) rho_bar += cell[i];
          for (int d = 0; d < 3; ++d) (*velocity_)[3 * k + static_cast<std::size_t>(d)] = j[d];
          (*pressure_)[k] = Desc::cs2 * rho_bar;
        }
  }

 private:
  const VoxelGrid* grid_;
  Layout layout_;
  std::vector<T>* velocity_;
  std::vector<T>* pressure_;
};

bool mpi_started_here = false;

void finalise_mpi_at_exit() {
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (mpi_started_here && !finalised) MPI_Finalize();
}

/// The plane `index` of `box` across `axis`.
plb::Box3D slice(plb::Box3D b, int axis, plb::plint index) {
  if (axis == 0) b.x0 = b.x1 = index;
  if (axis == 1) b.y0 = b.y1 = index;
  if (axis == 2) b.z0 = b.z1 = index;
  return b;
}

plb::Box3D layer(const Layout& L, int axis, plb::plint index) { return slice(L.interior(), axis, index); }

/// The nodes MirrorFaces fills next to a mirror face: the interior layer, and along a no-slip
/// axis its bounce-back ghost nodes too (a wall node next to the face receives from the ghost
/// layer what the mirror image would send it, as a fluid node does).
plb::Box3D mirror_layer(const Layout& L, int axis, plb::plint index) {
  plb::Box3D b = layer(L, axis, index);
  plb::plint* lo[3] = {&b.x0, &b.y0, &b.z0};
  plb::plint* hi[3] = {&b.x1, &b.y1, &b.z1};
  for (int a = 0; a < 3; ++a)
    if (a != axis && L.faces[a] == Face::no_slip) {
      *lo[a] = 0;
      *hi[a] = L.lattice_size(a) - 1;
    }
  return b;
}

}  // namespace

void start_parallel_runtime() {
  static bool started = false;
  if (started) return;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    // As lib/linalg's hypre runtime: an isolated singleton starts no daemon (see there).
    setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
    int provided = 0;
    if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS)
      throw RunError("lbm: MPI_Init_thread failed; the lattice-Boltzmann model runs on MPI");
    mpi_started_here = true;
    std::atexit(finalise_mpi_at_exit);
  }
  plb::global::mpi().init(MPI_COMM_WORLD);
  started = true;
}

int world_rank() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) return 0;
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int world_size() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) return 1;
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

std::string palabos_summary() { return "Palabos 1.5 (MPI, D3Q19, TRT Stokes)"; }

namespace {

using Lattice = plb::MultiBlockLattice3D<T, P2F_DESCRIPTOR>;

void check_params(const VoxelGrid& grid, const StokesParams& p) {
  if (p.axis < 0 || p.axis > 2) throw InputError(fmt::format("lbm: flow axis {} is not 0, 1 or 2", p.axis));
  if (p.faces[p.axis] != Face::flow && p.faces[p.axis] != Face::periodic)
    throw InputError("lbm: the faces of the flow axis must be pressure faces or periodic");
  for (int a = 0; a < 3; ++a)
    if (a != p.axis && p.faces[a] == Face::flow)
      throw InputError("lbm: pressure faces only on the flow axis");
  if (!(p.tau > 0.5)) throw InputError(fmt::format("lbm: tau {} must exceed 1/2", p.tau));
  if (!(p.magic > 0)) throw InputError(fmt::format("lbm: the TRT parameter {} must be > 0", p.magic));
  if (static_cast<std::int64_t>(grid.solid.size()) != grid.size()) throw RunError("lbm: grid not voxelised");
}

/// The lattice of `grid` with its dynamics, solids, ghost layers and face processors, at rest.
std::unique_ptr<Lattice> build_lattice(const VoxelGrid& grid, const StokesParams& p, const Layout& L) {
  const T omega_plus = 1 / p.tau;
  const T lambda_plus = p.tau - 0.5;
  const T omega_minus = 1 / (0.5 + p.magic / lambda_plus);
  plb::Array<T, 3> force(0, 0, 0);
  force[p.axis] = p.force;
  auto lattice = std::make_unique<Lattice>(L.lattice_size(0), L.lattice_size(1), L.lattice_size(2),
                                           new StokesTrt(omega_plus, omega_minus, force));
  for (int a = 0; a < 3; ++a) lattice->periodicity().toggle(a, !L.ghost[a]);
  // Ghost layers: no dynamics (overwritten through MirrorFaces) or no-slip bounce-back walls;
  // the no-slip slabs come second, so they own the edges they share with the others.
  for (const bool no_slip : {false, true})
    for (int a = 0; a < 3; ++a) {
      if (!L.ghost[a] || (p.faces[a] == Face::no_slip) != no_slip) continue;
      for (plb::plint index : {plb::plint(0), L.lattice_size(a) - 1}) {
        plb::Box3D slab = slice(lattice->getBoundingBox(), a, index);
        if (no_slip) plb::defineDynamics(*lattice, slab, new plb::BounceBack<T, P2F_DESCRIPTOR>(1.));
        else plb::defineDynamics(*lattice, slab, new plb::NoDynamics<T, P2F_DESCRIPTOR>(1.));
      }
    }
  plb::applyProcessingFunctional(new AssignSolids(&grid, L), lattice->getBoundingBox(), *lattice);
  plb::applyProcessingFunctional(new StartAtRest, lattice->getBoundingBox(), *lattice);
  for (int a = 0; a < 3; ++a) {
    if (!L.ghost[a] || (p.faces[a] != Face::slip && p.faces[a] != Face::flow)) continue;
    plb::integrateProcessingFunctional(new MirrorFaces(L), mirror_layer(L, a, L.first(a)), *lattice);
    if (L.n[a] > 1) plb::integrateProcessingFunctional(new MirrorFaces(L), mirror_layer(L, a, L.last(a)), *lattice);
  }
  lattice->initialize();
  return lattice;
}

/// Streams until two checks in a row are below the tolerances (or max_iterations), filling
/// the fluxes, the iterations and the convergence of `r`.
void iterate(Lattice& lattice, const VoxelGrid& grid, const StokesParams& p, const Layout& L, StokesResult& r) {
  const std::int64_t n_nodes = grid.size();
  r.check_interval = p.check_interval > 0
                         ? p.check_interval
                         : std::max<std::int64_t>(10, std::max({grid.n[0], grid.n[1], grid.n[2]}) / 2);
  auto mean_momentum = [&](plb::Box3D box, double nodes) {
    MomentumSum sum(p.axis);
    plb::applyProcessingFunctional(sum, box, lattice);
    return sum.sum() / nodes;
  };
  const double layer_nodes = static_cast<double>(n_nodes) / static_cast<double>(grid.n[p.axis]);
  T previous = 0;
  std::int64_t steady_checks = 0;
  // Nodes whose links along the force all end on walls (one-node gaps across the flow, beside
  // a mirror face too) exchange that momentum with the walls only; with full-way bounce-back
  // (two steps out and back) they keep undamped oscillations of period 2 and 4 about their
  // steady value. The fluxes are therefore means over the last `window` steps of each check,
  // which such an orbit leaves exactly at its centre, the steady state.
  constexpr std::int64_t window = 4;
  while (r.iterations < p.max_iterations) {
    const std::int64_t interval = std::max(r.check_interval, window);
    for (std::int64_t s = 0; s < interval - window; ++s) lattice.collideAndStream();
    T U = 0, in = 0, out = 0;
    for (std::int64_t s = 0; s < window; ++s) {
      lattice.collideAndStream();
      U += mean_momentum(L.interior(), static_cast<double>(n_nodes)) / window;
      in += mean_momentum(layer(L, p.axis, L.first(p.axis)), layer_nodes) / window;
      out += mean_momentum(layer(L, p.axis, L.last(p.axis)), layer_nodes) / window;
    }
    r.iterations += interval;
    if (!std::isfinite(U) || std::abs(U) > 0.5)
      throw RunError(fmt::format("lbm: the flow diverged at iteration {} (mean velocity {:.3e} lattice units)",
                                 r.iterations, U));
    r.relative_change = U != 0 ? std::abs(U - previous) / std::abs(U) : 1.0;
    previous = U;
    r.superficial_velocity = U;
    r.flux_in = in;
    r.flux_out = out;
    r.flux_balance = U != 0 ? std::abs(r.flux_in - r.flux_out) / std::abs(U) : 1.0;
    if (p.on_check && world_rank() == 0) p.on_check(r.iterations, U, r.relative_change, r.flux_balance);
    // Two checks in a row below the tolerances: one quiet interval can be a turning point.
    if (r.relative_change < p.tolerance && r.flux_balance < p.balance_tolerance) {
      if (++steady_checks >= 2) {
        r.converged = true;
        break;
      }
    } else {
      steady_checks = 0;
    }
  }
}

/// Velocity and pressure per node of `grid`, summed over the ranks onto rank 0.
void gather_fields(Lattice& lattice, const VoxelGrid& grid, const Layout& L, StokesResult& r) {
  const std::int64_t n_nodes = grid.size();
  std::vector<T> velocity(static_cast<std::size_t>(3 * n_nodes), 0.0), pressure(static_cast<std::size_t>(n_nodes), 0.0);
  plb::applyProcessingFunctional(new CopyFields(&grid, L, &velocity, &pressure), L.interior(), lattice);
  if (world_size() > 1) {
    const int root = 0;
    const bool me = world_rank() == root;
    MPI_Reduce(me ? MPI_IN_PLACE : velocity.data(), velocity.data(), static_cast<int>(velocity.size()), MPI_DOUBLE,
               MPI_SUM, root, MPI_COMM_WORLD);
    MPI_Reduce(me ? MPI_IN_PLACE : pressure.data(), pressure.data(), static_cast<int>(pressure.size()), MPI_DOUBLE,
               MPI_SUM, root, MPI_COMM_WORLD);
  }
  if (world_rank() == 0) {
    r.velocity = std::move(velocity);
    r.pressure = std::move(pressure);
  }
}

}  // namespace

StokesResult solve_stokes(const VoxelGrid& grid, const StokesParams& p) {
  start_parallel_runtime();
  Stopwatch clock;
  check_params(grid, p);
  Layout L;
  L.flow_axis = p.axis;
  L.faces = p.faces;
  for (int a = 0; a < 3; ++a) {
    L.n[a] = grid.n[a];
    L.ghost[a] = p.faces[a] != Face::periodic;
  }
  const std::unique_ptr<Lattice> lattice = build_lattice(grid, p, L);
  StokesResult r;
  r.ranks = world_size();
  r.viscosity = (p.tau - 0.5) / 3;
  iterate(*lattice, grid, p, L, r);
  r.K = r.viscosity * r.superficial_velocity / p.force;
  if (p.keep_fields) gather_fields(*lattice, grid, L, r);
  r.seconds = clock.seconds();
  r.mlups = static_cast<double>(grid.size()) * static_cast<double>(r.iterations) / std::max(r.seconds, 1e-9) / 1e6;
  return r;
}

}  // namespace p2f::lbm
