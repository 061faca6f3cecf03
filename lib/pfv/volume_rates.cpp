#include "pfv/volume_rates.hpp"

#include "pfv/detail/cell_split.hpp"

#include <Eigen/Geometry>

#include <cmath>

namespace p2f::pfv {

using detail::Split;
using triangulation::wall_axis;
using triangulation::wall_coordinate;

namespace {

Real sign_of(Real x) { return x < 0 ? -1.0 : 1.0; }

/// Height h = |p_a - W| of a point above wall w, with dh/dp_a and dh/du (u the wall's outward
/// displacement: W moves by wall_sign(w) u).
struct Height {
  Real h, dp, du;
};
Height height(const Vec3& p, int w, const Box& box) {
  const Real d = p[wall_axis(w)] - wall_coordinate(w, box);
  const Real s = sign_of(d);
  return {std::abs(d), s, -s * wall_sign(w)};
}

/// Gradients of one cell, written into slot order: dV/dx of each sphere slot, and for a wall
/// slot dV/du along the wall's outward normal n (u its outward displacement), so that dV/dt is
/// the sum over the slots of gradient . velocity.
void cell_gradient(const Split& s, const particles::ParticleSet& sp, const Box& box, std::array<Vec3, 4>& gx) {
  for (auto& g : gx) g.setZero();
  auto P = [&](int m) -> const Vec3& { return sp.position[static_cast<std::size_t>(s.spheres[static_cast<std::size_t>(m)])]; };
  auto GX = [&](int m) -> Vec3& { return gx[static_cast<std::size_t>(s.sphere_slot[static_cast<std::size_t>(m)])]; };
  auto W = [&](int m) { return s.walls[static_cast<std::size_t>(m)]; };
  auto GU = [&](int m, Real du) {  // dV/du of the m-th wall, along its outward normal
    gx[static_cast<std::size_t>(s.wall_slot[static_cast<std::size_t>(m)])][wall_axis(W(m))] = du * wall_sign(W(m));
  };
  switch (s.n_walls) {
    case 0: {  // V = |D| / 6, D = (P1 - P0) . ((P2 - P0) x (P3 - P0))
      const Vec3 e1 = P(1) - P(0), e2 = P(2) - P(0), e3 = P(3) - P(0);
      const Real c = sign_of(e1.dot(e2.cross(e3))) / 6.0;
      GX(1) = c * e2.cross(e3);
      GX(2) = c * e3.cross(e1);
      GX(3) = c * e1.cross(e2);
      GX(0) = -(GX(1) + GX(2) + GX(3));
      break;
    }
    case 1: {  // V = A H / 3: A the triangle's area projected on the wall, H the sum of heights
      const int a = wall_axis(W(0)), u = (a + 1) % 3, v = (a + 2) % 3;
      const Vec3 d1 = P(1) - P(0), d2 = P(2) - P(0);
      const Real E = d1[u] * d2[v] - d1[v] * d2[u];  // twice the signed projected area
      const Real A = 0.5 * std::abs(E), cE = 0.5 * sign_of(E);
      const Height h0 = height(P(0), W(0), box), h1 = height(P(1), W(0), box), h2 = height(P(2), W(0), box);
      const Real H = h0.h + h1.h + h2.h;
      // dA/dP1 = cE (d2_v, -d2_u), dA/dP2 = cE (-d1_v, d1_u), dA/dP0 = -(sum).
      Vec3 a1 = Vec3::Zero(), a2 = Vec3::Zero();
      a1[u] = cE * d2[v];
      a1[v] = -cE * d2[u];
      a2[u] = -cE * d1[v];
      a2[v] = cE * d1[u];
      GX(1) = H / 3.0 * a1;
      GX(2) = H / 3.0 * a2;
      GX(0) = -(GX(1) + GX(2));
      GX(0)[a] += A / 3.0 * h0.dp;
      GX(1)[a] += A / 3.0 * h1.dp;
      GX(2)[a] += A / 3.0 * h2.dp;
      GU(0, A / 3.0 * (h0.du + h1.du + h2.du));
      break;
    }
    case 2: {  // V = |P0_k - P1_k| Q, Q the integral of h1 h2 along the segment
      const int k = 3 - wall_axis(W(0)) - wall_axis(W(1));
      const int a1 = wall_axis(W(0)), a2 = wall_axis(W(1));
      const Height h1a = height(P(0), W(0), box), h2a = height(P(0), W(1), box);
      const Height h1b = height(P(1), W(0), box), h2b = height(P(1), W(1), box);
      const Real delta = P(0)[k] - P(1)[k], L = std::abs(delta), cd = sign_of(delta);
      const Real Q = h1a.h * h2a.h / 3 + h1b.h * h2b.h / 3 + (h1a.h * h2b.h + h1b.h * h2a.h) / 6;
      const Real dQ_h1a = h2a.h / 3 + h2b.h / 6, dQ_h2a = h1a.h / 3 + h1b.h / 6;
      const Real dQ_h1b = h2b.h / 3 + h2a.h / 6, dQ_h2b = h1b.h / 3 + h1a.h / 6;
      GX(0)[k] = cd * Q;
      GX(1)[k] = -cd * Q;
      GX(0)[a1] = L * dQ_h1a * h1a.dp;
      GX(0)[a2] = L * dQ_h2a * h2a.dp;
      GX(1)[a1] = L * dQ_h1b * h1b.dp;
      GX(1)[a2] = L * dQ_h2b * h2b.dp;
      GU(0, L * (dQ_h1a * h1a.du + dQ_h1b * h1b.du));
      GU(1, L * (dQ_h2a * h2a.du + dQ_h2b * h2b.du));
      break;
    }
    default: {  // V = h1 h2 h3
      const Height h1 = height(P(0), W(0), box), h2 = height(P(0), W(1), box), h3 = height(P(0), W(2), box);
      GX(0)[wall_axis(W(0))] = h1.dp * h2.h * h3.h;
      GX(0)[wall_axis(W(1))] = h2.dp * h1.h * h3.h;
      GX(0)[wall_axis(W(2))] = h3.dp * h1.h * h2.h;
      GU(0, h1.du * h2.h * h3.h);
      GU(1, h2.du * h1.h * h3.h);
      GU(2, h3.du * h1.h * h2.h);
      break;
    }
  }
}

}  // namespace

VolumeRateOperator build_volume_rates(const triangulation::PoreMesh& mesh, const particles::ParticleSet& sp) {
  const std::size_t n = mesh.n_cells();
  VolumeRateOperator op;
  op.gradient.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) cell_gradient(detail::split(mesh.cell_vertices[k]), sp, mesh.box, op.gradient[k]);
  return op;
}

void cell_volume_rates(const triangulation::PoreMesh& mesh, const VolumeRateOperator& op,
                       std::span<const Vec3> velocity, const std::array<Real, n_walls>& wall_velocity,
                       std::vector<Real>& rate) {
  const std::size_t n = mesh.n_cells();
  rate.resize(n);
  // One velocity table for both kinds of vertex, so the loop has no branch: the walls' velocity
  // vectors first, in the order of their (negative) vertex references, then the spheres'.
  // (dV/du n) . (u n) is dV/du u exactly: n has one component, +1 or -1.
  thread_local std::vector<Vec3> table;
  table.resize(n_walls + velocity.size());
  for (int w = 0; w < n_walls; ++w) {
    Vec3 v = Vec3::Zero();
    v[wall_axis(w)] = wall_velocity[static_cast<std::size_t>(w)] * wall_sign(w);
    table[static_cast<std::size_t>(n_walls + triangulation::wall_vertex(w))] = v;
  }
  std::copy(velocity.begin(), velocity.end(), table.begin() + n_walls);
  const Vec3* at = table.data() + n_walls;  // at[v] for a vertex reference v >= -n_walls
  // A few flops per cell: threads only pay for themselves on large meshes (at 5 700 cells on a
  // loaded 2-core machine they made this loop 10 x slower).
#pragma omp parallel for schedule(static) if (n >= 50000)
  for (std::size_t k = 0; k < n; ++k) {
    const auto& vertex = mesh.cell_vertices[k];
    const auto& g = op.gradient[k];
    rate[k] = ((g[0].dot(at[vertex[0]]) + g[1].dot(at[vertex[1]])) + g[2].dot(at[vertex[2]])) + g[3].dot(at[vertex[3]]);
  }
}

}  // namespace p2f::pfv
