// Exact cone–object intersection predicates (paper §3): does any point of a primitive lie inside the cone
// solid {x : |x - axis line| <= h t, tMin <= t <= tMax}, t the distance along the axis? The cone buffer uses
// them as cheap rejects; the cone BVH (elsewhere) adds cone-vs-box.
#pragma once

#include "cone/cone.h"
#include "core/math.h"

namespace ct {

/// §3.1: true when the ball (centre c, radius r >= 0) meets the cone solid between tMin and tMax.
/// Exact: the distance from c to the solid, computed in the meridian half-plane through c (the cone is
/// rotationally symmetric), compared with r. Handles tMax = +inf and tMin = 0 (the apex belongs to the cone).
bool coneIntersectsSphere(const Cone& cone, const Vec3& c, float r);

/// §3.2: true when the triangle abc meets the cone solid. The triangle is clipped to the slab
/// tMin' <= z <= tMax in the cone frame (tMin' = max(tMin, 1e-9 * triangle scale), so a triangle touching
/// the cone only at its apex does not count), projected into the cone's-eye view (x/z, y/z), and the
/// projected convex polygon tested against the rim circle of radius h: the centre inside the polygon, or an
/// edge (or a vertex) within distance h of the centre. Degenerate (collinear) triangles are handled as
/// segments; non-finite vertices give false.
bool coneIntersectsTriangle(const Cone& cone, const Vec3& a, const Vec3& b, const Vec3& c);

/// §3.3: true when the infinite plane through p with unit normal n meets the cone solid. A linear function
/// takes its extremes over the solid on its two end discs, so the test is: the signed distance is <= 0
/// somewhere and >= 0 somewhere on the discs at tMin and tMax (closed form; tMax = +inf handled by limits).
bool coneIntersectsPlane(const Cone& cone, const Vec3& p, const Vec3& n);

}  // namespace ct
