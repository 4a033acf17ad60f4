// Exact spherical-geometry answers in double precision: cap solid angles, the overlap of two caps (the visible
// fraction of a sphere light behind a sphere occluder), the unoccluded cosine integral of a sphere light with
// horizon clipping, and the mass of a Phong lobe over a light's cap. Tests and benchmarks judge the cone
// tracer (paper §3, §4) against these.
#pragma once

#include <cmath>

#include "core/math.h"

namespace ct {

/// Angle (radians, [0, pi]) between two nonzero vectors, accurate for tiny and near-pi angles.
inline double angleBetween(const Vec3d& a, const Vec3d& b) { return std::atan2(length(cross(a, b)), dot(a, b)); }

/// Solid angle (sr) of a spherical cap of half-angle `halfAngle` in [0, pi]: 2 pi (1 - cos a) = 4 pi sin^2(a/2).
double capSolidAngle(double halfAngle);

/// Solid angle (sr) of the intersection of two spherical caps with half-angles a1, a2 whose axes are `gamma`
/// apart (radians; a1, a2 in [0, pi], gamma in [0, pi]; caps wider than a hemisphere are reduced to their
/// complements). Exact closed form: 0 when disjoint (gamma >= a1 + a2), the smaller cap when one lies inside the
/// other (gamma <= |a1 - a2|), otherwise the lens area 2 a1' (1 - cos a1) + 2 a2' (1 - cos a2) - 2 E, where a1', a2'
/// are the angles at the cap axes of the spherical triangle (axis1, axis2, boundary intersection point) and E its
/// spherical excess (Gauss-Bonnet; equivalent to Tovchigrechko & Vakser 2001, Proteins 44:320, and Mazonka 2012,
/// arXiv:1205.1396). Angles by the half-angle formulas and E by L'Huilier's theorem, well conditioned everywhere.
double capOverlapSolidAngle(double a1, double a2, double gamma);

/// Fraction in [0, 1] of a sphere light (centre c, radius R) visible from point x past one sphere occluder
/// (centre o, radius r): 1 - capOverlap(light cap, occluder cap) / capSolidAngle(light cap).
/// Assumes x lies outside both spheres and the two spheres are disjoint (|c - o| >= R + r). For disjoint spheres
/// every ray from x that meets both meets them in the same order; the occluder is in front exactly when x is not
/// on the light's side of the light's tangent plane facing the occluder (dot(x - o, u) < |c - o| - R with
/// u = (c - o) / |c - o|). An occluder behind the light occludes nothing (returns 1); x inside the occluder gives 0.
double visibleFractionBehindSphere(Vec3d x, Vec3d c, double R, Vec3d o, double r);

/// Unoccluded integral (sr) over a sphere light's cap of max(0, n.w), for the cap of half-angle a with
/// sinA = sin a = R / d in [0, 1] and cosTheta = n . (unit direction to the light's centre) in [-1, 1]:
/// pi sin^2 a cosTheta when the cap is wholly above the horizon (cosTheta >= sin a), 0 when wholly below
/// (cosTheta <= -sin a), and when the horizon cuts the cap Snyder's closed form for the clipped cap
/// (J. Snyder 1996, "Area light sources for real-time graphics", MSR-TR-96-11; as in Lagarde & de Rousiers 2014,
/// "Moving Frostbite to PBR", sphere illuminance with horizon handling):
///   (cosTheta acos(y) - x sinTheta sqrt(1 - y^2)) sin^2 a + atan(sinTheta sqrt(1 - y^2) / x),
///   x = cot a, y = -x cosTheta / sinTheta.
/// Multiply by the light's radiance for irradiance.
double sphereLightCosineIntegral(double sinA, double cosTheta);

/// Mass of the normalized Phong lobe (e+1)/(2 pi) max(0, w.r)^e (exponent e > 0, unit axis r) over the cap of
/// directions within half-angle `a` (radians, (0, pi]) of the unit axis `toLight`, restricted to the hemisphere
/// w.n > 0 of the unit geometric normal n. Dimensionless, in [0, 1]. Computed by integrating over the lobe's
/// polar angle with the azimuthal extent of (cap and hemisphere) found in closed form per polar angle, with
/// adaptive Gauss-Kronrod (7-15) quadrature between the analytic breakpoints to the relative tolerance `relTol`
/// (the default: about 1e-9 relative accuracy, absolute floor 1e-15). Inputs are normalized internally.
double phongLobeOverCap(const double r[3], double e, const double toLight[3], double a, const double n[3],
                        double relTol = 1e-10);

/// Largest order phongLobeOverCapGauss accepts.
constexpr int kMaxGaussOrder = 64;

/// The same mass as phongLobeOverCap by a fixed-order rule, for the renderer's inner loops: on each piece between
/// the breakpoints that meets the cap, `order`-point Gauss-Legendre (clamped to [1, kMaxGaussOrder]) after the
/// smoothstep map (3 s^2 - 2 s^3, smooth at the square-root ends) of q = sqrt(1 - cos^(e+1) theta), in which the
/// lobe's measure is 2 q dq for every exponent (the piece reaching theta = pi/2 in theta itself). The error falls
/// with the order, algebraically where a cap boundary passes close to the lobe axis (the share's pole at theta = 0
/// lies near the piece): worst of 400 random configurations 1.7e-3, 6e-5, 3e-6, 2e-7 (absolute, of the lobe's unit
/// mass) at orders 6, 8, 16, 32 (tests/spherical_test.cpp). These bounds hold for caps up to half-angle 0.5 rad:
/// wider caps with the horizon cutting them and the lobe axis near their rim err by up to 0.26 at order 8, so
/// callers take phongLobeOverCap there (lobeOverCap in lights/light.h).
double phongLobeOverCapGauss(const double r[3], double e, const double toLight[3], double a, const double n[3],
                             int order = 8);

}  // namespace ct
