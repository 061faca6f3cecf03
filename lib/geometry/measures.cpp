#include "geometry/measures.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace p2f::geometry {

Real solid_angle(const Vec3& o, const Vec3& a, const Vec3& b, const Vec3& c) {
  return solid_angle_with_direction(o, a, b, c - o);
}

Real solid_angle_with_direction(const Vec3& o, const Vec3& a, const Vec3& b, const Vec3& dir) {
  const Vec3 A = a - o, B = b - o, C = dir;
  const Real la = A.norm(), lb = B.norm(), lc = C.norm();
  const Real numerator = std::abs(A.dot(B.cross(C)));
  const Real denominator = la * lb * lc + A.dot(B) * lc + A.dot(C) * lb + B.dot(C) * la;
  return 2.0 * std::atan2(numerator, denominator);
}

Real tetrahedron_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return std::abs((b - a).dot((c - a).cross(d - a))) / 6.0;
}

Vec3 triangle_area_vector(const Vec3& a, const Vec3& b, const Vec3& c) {
  return 0.5 * (b - a).cross(c - a);
}

Real interior_angle(const Vec3& at, const Vec3& b, const Vec3& c) {
  const Vec3 u = b - at, v = c - at;
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

namespace {

/// Signed area of disc(0, r) intersected with triangle (0, p, q); the sign is that of
/// (p x q) . n. The segment pq is split where it crosses the circle; each piece contributes a
/// triangle (inside the circle) or a circular sector (outside).
Real disc_triangle_signed(const Vec3& p, const Vec3& q, Real r, const Vec3& n) {
  const Vec3 d = q - p;
  const Real a = d.squaredNorm();
  if (a == 0.0) return 0.0;
  const Real b = p.dot(d), c = p.squaredNorm() - r * r;
  Real ts[4] = {0.0, 0.0, 0.0, 1.0};
  int k = 1;
  const Real disc = b * b - a * c;
  if (disc > 0) {
    const Real s = std::sqrt(disc);
    for (Real t : {(-b - s) / a, (-b + s) / a})
      if (t > 0.0 && t < 1.0) ts[k++] = t;
  }
  ts[k++] = 1.0;
  Real area = 0.0;
  for (int i = 0; i + 1 < k; ++i) {
    const Vec3 u = p + ts[i] * d, v = p + ts[i + 1] * d;
    const Vec3 m = 0.5 * (u + v);
    const Real sign = u.cross(v).dot(n) >= 0 ? 1.0 : -1.0;
    if (m.squaredNorm() <= r * r) {
      area += 0.5 * u.cross(v).dot(n);
    } else {
      area += sign * 0.5 * r * r * std::atan2(u.cross(v).norm(), u.dot(v));
    }
  }
  return area;
}

}  // namespace

Real disc_polygon_area(const Vec3& centre, Real r, std::span<const Vec3> polygon) {
  if (polygon.size() < 3 || r <= 0) return 0.0;
  Vec3 n = Vec3::Zero();
  for (std::size_t i = 0; i < polygon.size(); ++i)
    n += (polygon[i] - centre).cross(polygon[(i + 1) % polygon.size()] - centre);
  const Real ln = n.norm();
  if (ln == 0.0) {
    // The centre may sit on the polygon's boundary: take the normal from the polygon itself.
    for (std::size_t i = 1; i + 1 < polygon.size(); ++i)
      n += (polygon[i] - polygon[0]).cross(polygon[i + 1] - polygon[0]);
    if (n.norm() == 0.0) return 0.0;
  }
  n.normalize();
  Real area = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i)
    area += disc_triangle_signed(polygon[i] - centre, polygon[(i + 1) % polygon.size()] - centre, r, n);
  return std::abs(area);
}

std::optional<Vec3> power_centre(const Vec3& p0, Real w0, const Vec3& p1, Real w1, const Vec3& p2,
                                 Real w2, const Vec3& p3, Real w3) {
  // |x - p_k|^2 - w_k = |x - p_0|^2 - w_0  <=>  2 (p_k - p_0) . x = |p_k|^2 - |p_0|^2 - w_k + w_0,
  // written relative to p_0 for accuracy.
  Eigen::Matrix3d A;
  Vec3 rhs;
  const Vec3 d[3] = {p1 - p0, p2 - p0, p3 - p0};
  const Real w[3] = {w1, w2, w3};
  for (int k = 0; k < 3; ++k) {
    A.row(k) = 2.0 * d[k].transpose();
    rhs[k] = d[k].squaredNorm() - w[k] + w0;
  }
  const Real scale = d[0].norm() * d[1].norm() * d[2].norm();
  const Real det = A.determinant() / 8.0;
  if (!(std::abs(det) > 1e-14 * scale)) return std::nullopt;
  return Vec3(p0 + A.partialPivLu().solve(rhs));
}

}  // namespace p2f::geometry
