#include "dense_packing.hpp"

#include "particles/loose_cloud.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace p2f::bench {

namespace {

/// Uniform grid in which each sphere is registered in every cell its bounding cube touches,
/// so that a query only scans the cells of its own bounding cube (a fine sphere next to
/// coarse ones sees a few cells, not the whole reach of the largest sphere).
class CellGrid {
 public:
  CellGrid(const Box& box, double cell) : lo_(box.lo), h_(cell) {
    for (int d = 0; d < 3; ++d) dims_[d] = std::max(1L, static_cast<long>(box.size()[d] / h_));
    head_.assign(static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]), -1);
  }
  void build(const particles::ParticleSet& s) {
    std::fill(head_.begin(), head_.end(), -1);
    next_.clear();
    owner_.clear();
    for (std::size_t i = 0; i < s.n(); ++i)
      visit(s.position[i], s.radius[i], [&](std::size_t c) {
        owner_.push_back(static_cast<long>(i));
        next_.push_back(head_[c]);
        head_[c] = static_cast<long>(owner_.size()) - 1;
      });
  }
  /// Distinct spheres registered in the cells of the bounding cube of (p, r).
  void candidates(const Vec3& p, double r, std::vector<std::size_t>& out) const {
    out.clear();
    visit(p, r, [&](std::size_t c) {
      for (long e = head_[c]; e >= 0; e = next_[static_cast<std::size_t>(e)])
        out.push_back(static_cast<std::size_t>(owner_[static_cast<std::size_t>(e)]));
    });
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

 private:
  template <class F>
  void visit(const Vec3& p, double r, const F& f) const {
    std::array<long, 3> a{}, b{};
    for (int d = 0; d < 3; ++d) {
      a[d] = std::clamp(static_cast<long>(std::floor((p[d] - r - lo_[d]) / h_)), 0L, dims_[d] - 1);
      b[d] = std::clamp(static_cast<long>(std::floor((p[d] + r - lo_[d]) / h_)), 0L, dims_[d] - 1);
    }
    for (long i = a[0]; i <= b[0]; ++i)
      for (long j = a[1]; j <= b[1]; ++j)
        for (long k = a[2]; k <= b[2]; ++k) f(static_cast<std::size_t>((i * dims_[1] + j) * dims_[2] + k));
  }
  Vec3 lo_;
  double h_;
  std::array<long, 3> dims_{1, 1, 1};
  std::vector<long> head_, next_, owner_;
};

/// Overlap energy minimisation by FIRE (Bitzek et al. 2006, PRL 97:170201) on harmonic
/// soft spheres with walls, over a Verlet list. Dimensionless: stiffness 1, mass (r / r_min)^3,
/// time in units of sqrt(m_min / k).
class Minimiser {
 public:
  Minimiser(particles::ParticleSet& s, const Box& box, double r_min)
      : s_(s), box_(box), r_min_(r_min), skin_(0.4 * r_min) {}

  /// Runs FIRE until the worst overlap / smaller radius is below `tolerance`; returns it.
  double run(double tolerance, int max_iterations) {
    const std::size_t n = s_.n();
    std::vector<Vec3> v(n, Vec3::Zero()), f(n);
    std::vector<double> mass(n);
    for (std::size_t i = 0; i < n; ++i) mass[i] = std::pow(s_.radius[i] / r_min_, 3);
    rebuild();
    double dt = 0.05, alpha = 0.1, worst = forces(f);
    int positive = 0;
    for (int it = 0; it < max_iterations && worst >= tolerance; ++it) {
      double P = 0, vnorm = 0, fnorm = 0;
      for (std::size_t i = 0; i < n; ++i) {
        P += f[i].dot(v[i]);
        vnorm += v[i].squaredNorm();
        fnorm += f[i].squaredNorm();
      }
      vnorm = std::sqrt(vnorm);
      fnorm = std::sqrt(fnorm);
      if (P > 0) {
        for (std::size_t i = 0; i < n; ++i) v[i] = (1 - alpha) * v[i] + alpha * vnorm * f[i] / std::max(fnorm, 1e-300);
        if (++positive > 5) {
          dt = std::min(1.1 * dt, 0.5);
          alpha *= 0.99;
        }
      } else {
        for (auto& x : v) x.setZero();
        dt *= 0.5;
        alpha = 0.1;
        positive = 0;
      }
      double max_move = 0;
      for (std::size_t i = 0; i < n; ++i) {
        v[i] += dt * f[i] / mass[i];
        const Vec3 step = dt * v[i];
        s_.position[i] += step;
        moved_[i] += step;
        max_move = std::max(max_move, moved_[i].squaredNorm());
      }
      if (std::sqrt(max_move) > 0.5 * skin_) rebuild();
      worst = forces(f);
    }
    return worst;
  }

 private:
  void rebuild() {
    const double cell = std::max(2 * r_min_, box_.size().minCoeff() / 300);
    CellGrid grid(box_, cell);
    particles::ParticleSet inflated = s_;
    for (double& r : inflated.radius) r += 0.5 * skin_;
    grid.build(inflated);
    pairs_.clear();
    std::vector<std::size_t> near;
    for (std::size_t i = 0; i < s_.n(); ++i) {
      grid.candidates(s_.position[i], inflated.radius[i], near);
      for (std::size_t j : near) {
        if (j <= i) continue;
        const double reach = s_.radius[i] + s_.radius[j] + skin_;
        if ((s_.position[j] - s_.position[i]).squaredNorm() < reach * reach) pairs_.emplace_back(i, j);
      }
    }
    moved_.assign(s_.n(), Vec3::Zero());
  }

  /// Harmonic repulsion (stiffness 1 per unit of r_min) between overlapping pairs and against
  /// the walls. Returns the worst overlap / smaller radius.
  double forces(std::vector<Vec3>& f) const {
    for (auto& x : f) x.setZero();
    double worst = 0;
    for (const auto& [i, j] : pairs_) {
      const Vec3 d = s_.position[j] - s_.position[i];
      const double reach = s_.radius[i] + s_.radius[j], dist2 = d.squaredNorm();
      if (dist2 >= reach * reach) continue;
      const double dist = std::sqrt(dist2), overlap = reach - dist;
      worst = std::max(worst, overlap / std::min(s_.radius[i], s_.radius[j]));
      const Vec3 push = (overlap / r_min_) * (dist > 0 ? Vec3(d / dist) : Vec3::UnitX());
      f[i] -= push;
      f[j] += push;
    }
    for (std::size_t i = 0; i < s_.n(); ++i) {
      for (int d = 0; d < 3; ++d) {
        const double r = s_.radius[i];
        const double below = r - (s_.position[i][d] - box_.lo[d]), above = r - (box_.hi[d] - s_.position[i][d]);
        if (below > 0) f[i][d] += below / r_min_;
        if (above > 0) f[i][d] -= above / r_min_;
        worst = std::max({worst, below / r, above / r});
      }
    }
    return worst;
  }

  particles::ParticleSet& s_;
  const Box& box_;
  double r_min_, skin_;
  std::vector<std::pair<std::size_t, std::size_t>> pairs_;
  std::vector<Vec3> moved_;
};

}  // namespace

DensePacking make_dense_packing(const particles::PsdParams& psd, const DensePackingParams& params) {
  particles::LooseCloudParams cloud;
  cloud.n = params.n;
  cloud.porosity = 0.75;
  cloud.seed = params.seed;
  DensePacking out;
  out.packing = particles::make_loose_cloud(psd, cloud);
  auto& s = out.packing.spheres;
  const Box& box = out.packing.box;
  double solid = 0, r_min = 1e300;
  for (double r : s.radius) {
    solid += particles::sphere_volume(r);
    r_min = std::min(r_min, r);
  }
  double porosity = 1 - solid / box.volume();
  double step = 0.1;  // porosity decrease per growth step, halved when the packing jams
  while (porosity > params.target_porosity && step > 1e-3) {
    const double target = std::max(params.target_porosity, porosity - step);
    const double scale = std::cbrt((1 - target) / (1 - porosity));
    const particles::ParticleSet before = s;
    for (double& r : s.radius) r *= scale;
    ++out.growth_steps;
    Minimiser fire(s, box, r_min * scale);
    if (fire.run(params.max_overlap, 3000) >= params.max_overlap) {
      s = before;  // jammed at this step size: undo, try a smaller step
      step *= 0.5;
      continue;
    }
    r_min *= scale;
    solid *= scale * scale * scale;
    porosity = 1 - solid / box.volume();
  }
  Minimiser fire(s, box, r_min);
  out.worst_overlap = fire.run(params.max_overlap, 3000);
  out.porosity = particles::porosity(out.packing);
  s.set_density(0.0);
  return out;
}

}  // namespace p2f::bench
