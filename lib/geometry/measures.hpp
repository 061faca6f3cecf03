#pragma once
/// \file Pure geometric measures used by the pore model (docs/model.md section 3): solid
/// angles, triangle and tetrahedron measures, disc-polygon intersection, power centres.

#include "core/types.hpp"

#include <optional>
#include <span>

namespace p2f::geometry {

inline constexpr Real pi = 3.14159265358979323846;

/// Volume of a ball of radius r [m^3].
inline constexpr Real ball_volume(Real r) { return 4.0 / 3.0 * pi * r * r * r; }

/// Solid angle [sr] of the trihedral cone at `o` spanned by the rays to `a`, `b`, `c`
/// (Van Oosterom & Strackee 1983): tan(Omega/2) = |A.(BxC)| / (|A||B||C| + (A.B)|C| +
/// (A.C)|B| + (B.C)|A|) with A = a - o, ... Result in [0, 2 pi); 0 for a flat cone.
Real solid_angle(const Vec3& o, const Vec3& a, const Vec3& b, const Vec3& c);

/// Same, with the third ray given as a direction `dir` instead of a point.
Real solid_angle_with_direction(const Vec3& o, const Vec3& a, const Vec3& b, const Vec3& dir);

/// Volume of the tetrahedron abcd [m^3] (unsigned).
Real tetrahedron_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Area vector of the triangle abc: (b - a) x (c - a) / 2 [m^2].
Vec3 triangle_area_vector(const Vec3& a, const Vec3& b, const Vec3& c);

/// Interior angle at `at` between the rays to `b` and `c` [rad], in [0, pi].
Real interior_angle(const Vec3& at, const Vec3& b, const Vec3& c);

/// Area [m^2] of the intersection of the disc of radius r centred at `centre` with the convex
/// planar polygon `polygon` (vertices in order, coplanar with the centre), exactly: the sum over
/// the edges of the signed area of disc(centre) intersected with triangle (centre, p_i, p_i+1),
/// each a sum of triangle and circular-sector pieces.
Real disc_polygon_area(const Vec3& centre, Real r, std::span<const Vec3> polygon);

/// Power centre (weighted circumcentre) of four weighted points: the point x with equal power
/// |x - p_k|^2 - w_k for all k. nullopt when the points are coplanar (singular system).
std::optional<Vec3> power_centre(const Vec3& p0, Real w0, const Vec3& p1, Real w1, const Vec3& p2,
                                 Real w2, const Vec3& p3, Real w3);

/// Volume [m^3] of the part of the sphere (c, r) inside the box. Exact when the sphere crosses
/// the walls of at most one axis; across an edge or a corner the exact section area is
/// integrated along one axis (relative error < 1e-10).
Real sphere_volume_in_box(const Vec3& c, Real r, const Box& box);

/// Area [m^2] of the part of the sphere surface (c, r) inside the box: 2 pi r h per zone when
/// one axis is cut (Archimedes), else the exact in-box arc of each section integrated along one
/// axis (relative error < 1e-10).
Real sphere_area_in_box(const Vec3& c, Real r, const Box& box);

}  // namespace p2f::geometry
