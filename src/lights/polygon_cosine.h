// The cosine-weighted solid angle of a planar polygon light, clipped by the receiver's horizon.
#pragma once

#include "core/math.h"

namespace ct {

/// Integral of max(0, n.w) dw over the directions from the origin towards the convex planar polygon with corners
/// v[0..count) (relative to the receiving point; either winding, 3 <= count <= 8), n a unit normal: the polygon is
/// clipped to the half-space n.v >= 0 and then Lambert's edge formula (J. H. Lambert 1760; J. Arvo 1994, "The
/// irradiance Jacobian for partially occluded polyhedral sources") gives
///   1/2 |sum_i angle(v_i, v_i+1) n.(v_i x v_i+1) / |v_i x v_i+1||.
/// Exact to rounding; 0 when the polygon lies wholly below the horizon.
double polygonCosineIntegral(const Vec3d* v, int count, const Vec3d& n);

}  // namespace ct
