// Exact spherical-geometry answers (double precision). See spherical.h for the formulas and their sources.
#include "core/spherical.h"

#include <algorithm>
#include <array>
#include <vector>

namespace ct {
namespace {

constexpr double kPi64 = 3.14159265358979323846;
constexpr double kHalfPi64 = 0.5 * kPi64;

double clampd(double v, double lo, double hi) { return std::min(hi, std::max(lo, v)); }

// Gauss-Kronrod 7-15 rule on [-1, 1] (nodes/weights as tabulated in QUADPACK, Piessens et al. 1983).
constexpr std::array<double, 8> kXk = {0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                                       0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                                       0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                                       0.207784955007898467600689403773245, 0.0};
constexpr std::array<double, 8> kWk = {0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                                       0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                                       0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                                       0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
// Gauss 7-point weights for the Kronrod nodes with odd index (1, 3, 5, 7).
constexpr std::array<double, 4> kWg = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                                       0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

template <class F>
double gk15(const F& f, double lo, double hi, double* err) {
  const double c = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
  double fc = f(c);
  double k = fc * kWk[7], g = fc * kWg[3];
  for (int i = 0; i < 7; ++i) {
    const double s = f(c - h * kXk[i]) + f(c + h * kXk[i]);
    k += kWk[i] * s;
    if (i % 2 == 1) g += kWg[i / 2] * s;
  }
  *err = std::fabs((k - g) * h);
  return k * h;
}

template <class F>
double adaptiveGk(const F& f, double lo, double hi, double tol, int depth) {
  double err = 0;
  const double v = gk15(f, lo, hi, &err);
  if (err <= tol || depth >= 40) return v;
  const double mid = 0.5 * (lo + hi);
  return adaptiveGk(f, lo, mid, 0.5 * tol, depth + 1) + adaptiveGk(f, mid, hi, 0.5 * tol, depth + 1);
}

/// Gauss-Legendre nodes and weights on [0, 1], and the same after the smoothstep map u = 3 s^2 - 2 s^3: its nodes
/// u(x) and weights w u'(x).
struct GaussRule {
  std::vector<double> x, w, smoothX, smoothW;
};

/// The n-point rule (n in [1, kMaxGaussOrder]): nodes by Newton's method on the Legendre polynomial P_n from the
/// Tricomi initial guesses, weights 2 / ((1 - x^2) P_n'(x)^2) (halved for [0, 1]).
GaussRule makeGaussRule(int n) {
  GaussRule r;
  for (int i = 0; i < n; ++i) {
    double x = std::cos(kPi64 * (i + 0.75) / (n + 0.5)), dp = 1;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1);
      const double dx = p1 / dp;
      x -= dx;
      if (std::fabs(dx) < 1e-16) break;
    }
    r.x.push_back(0.5 * (1 - x));
    r.w.push_back(1.0 / ((1 - x * x) * dp * dp));
  }
  for (size_t k = 0; k < r.x.size(); ++k) {
    const double t = r.x[k];
    r.smoothX.push_back(t * t * (3.0 - 2.0 * t));
    r.smoothW.push_back(r.w[k] * 6.0 * t * (1.0 - t));
  }
  return r;
}

const GaussRule& gaussRule(int n) {
  static const std::vector<GaussRule> rules = [] {
    std::vector<GaussRule> v(kMaxGaussOrder + 1);
    for (int k = 1; k <= kMaxGaussOrder; ++k) v[k] = makeGaussRule(k);
    return v;
  }();
  return rules[std::clamp(n, 1, kMaxGaussOrder)];
}

/// x[k] = x[k]^p for x[k] >= 0, p > 0, by exp(p log x) (log 0 = -inf gives 0).
void powInPlace(double* x, size_t n, double p) {
  for (size_t k = 0; k < n; ++k) x[k] = std::exp(std::log(x[k]) * p);
}

/// Measure of the intersection of the circle arcs [-h1, h1] and [d - h2, d + h2] (h1, h2 in [0, pi]).
double arcOverlap(double h1, double h2, double d) {
  double sum = 0;
  for (int k = -1; k <= 1; ++k) {
    const double c = d + 2.0 * kPi64 * k;
    sum += std::max(0.0, std::min(h1, c + h2) - std::max(-h1, c - h2));
  }
  return std::min(sum, 2.0 * kPi64);
}

/// arccos(x) for x in [-1, 1] to 2e-8 absolute: sqrt(1 - |x|) times a degree-7 polynomial (Abramowitz & Stegun
/// 1964, 4.4.46), reflected for x < 0. One sqrt and eight multiply-adds instead of libm's acos.
double acosPoly(double x) {
  const double t = std::fabs(x);
  const double p = 1.5707963050 + t * (-0.2145988016 + t * (0.0889789874 + t * (-0.0501743046 + t * (0.0308918810 +
                   t * (-0.0170881256 + t * (0.0066700901 + t * -0.0012624911))))));
  const double v = std::sqrt(1.0 - t) * p;
  return x >= 0.0 ? v : kPi64 - v;
}

/// Half-width in [0, pi] of the azimuth arc where A + B cos(phi) >= t (B >= 0); kPoly: arccos by acosPoly.
template <bool kPoly>
double arcHalfWidth(double A, double B, double t) {
  if (B < 1e-300) return A >= t ? kPi64 : 0.0;
  const double x = clampd((t - A) / B, -1.0, 1.0);
  return kPoly ? acosPoly(x) : std::acos(x);
}

}  // namespace

double capSolidAngle(double halfAngle) {
  const double s = std::sin(0.5 * clampd(halfAngle, 0.0, kPi64));
  return 4.0 * kPi64 * s * s;
}

double capOverlapSolidAngle(double a1, double a2, double gamma) {
  a1 = clampd(a1, 0.0, kPi64);
  a2 = clampd(a2, 0.0, kPi64);
  gamma = clampd(gamma, 0.0, kPi64);
  if (a1 <= 0.0 || a2 <= 0.0) return 0.0;
  // Caps wider than a hemisphere: A n B = B \ (A^c n B), A^c the cap of half-angle pi - a about the antipode.
  if (a1 > kHalfPi64) return std::max(0.0, capSolidAngle(a2) - capOverlapSolidAngle(kPi64 - a1, a2, kPi64 - gamma));
  if (a2 > kHalfPi64) return std::max(0.0, capSolidAngle(a1) - capOverlapSolidAngle(a1, kPi64 - a2, kPi64 - gamma));
  if (gamma >= a1 + a2) return 0.0;                                          // disjoint
  if (gamma <= std::fabs(a1 - a2)) return capSolidAngle(std::min(a1, a2));  // one inside the other
  // Partial overlap: spherical triangle with sides a1 (axis1-P), a2 (axis2-P), gamma (axis1-axis2), P a point where
  // the two boundary circles cross. Half-angle formulas for its angles at the axes, L'Huilier for its excess.
  const double s = 0.5 * (a1 + a2 + gamma);
  const double ss = std::sin(s), s1 = std::sin(s - a1), s2 = std::sin(s - a2), sg = std::sin(s - gamma);
  const double alpha1 = 2.0 * std::atan2(std::sqrt(s1 * sg), std::sqrt(ss * s2));  // at axis1, opposite side a2
  const double alpha2 = 2.0 * std::atan2(std::sqrt(s2 * sg), std::sqrt(ss * s1));  // at axis2, opposite side a1
  const double t = std::tan(0.5 * s) * std::tan(0.5 * (s - a1)) * std::tan(0.5 * (s - a2)) *
                   std::tan(0.5 * (s - gamma));
  const double excess = 4.0 * std::atan(std::sqrt(std::max(0.0, t)));
  // Lens = sector of cap 1 + sector of cap 2 - the kite (two copies of the triangle), by Gauss-Bonnet.
  const double h1 = std::sin(0.5 * a1), h2 = std::sin(0.5 * a2);
  const double area = 4.0 * alpha1 * h1 * h1 + 4.0 * alpha2 * h2 * h2 - 2.0 * excess;
  return clampd(area, 0.0, capSolidAngle(std::min(a1, a2)));
}

double visibleFractionBehindSphere(Vec3d x, Vec3d c, double R, Vec3d o, double r) {
  const Vec3d toC = c - x, toO = o - x;
  const double dL = length(toC), dO = length(toO);
  if (dO <= r) return 0.0;          // x inside the occluder
  if (dL <= R) return 1.0;          // x inside the light: outside the documented domain
  const Vec3d co = c - o;
  const double dco = length(co);
  if (dco > 0.0 && dot(x - o, co) / dco >= dco - R) return 1.0;  // occluder behind the light
  const double aL = std::asin(std::min(1.0, R / dL));
  const double aO = std::asin(std::min(1.0, r / dO));
  const double gamma = angleBetween(toC, toO);
  return clampd(1.0 - capOverlapSolidAngle(aL, aO, gamma) / capSolidAngle(aL), 0.0, 1.0);
}

double sphereLightCosineIntegral(double sinA, double cosTheta) {
  sinA = clampd(sinA, 0.0, 1.0);
  cosTheta = clampd(cosTheta, -1.0, 1.0);
  const double sin2 = sinA * sinA;
  if (cosTheta >= sinA) return kPi64 * sin2 * cosTheta;  // wholly above the horizon
  if (cosTheta <= -sinA) return 0.0;                    // wholly below
  if (sinA >= 1.0) return 0.5 * kPi64 * (1.0 + cosTheta);  // hemisphere cap: limit of the formula below (x -> 0)
  // Horizon cuts the cap (Snyder 1996). Here |cosTheta| < sinA <= 1, so sinTheta > 0 and |y| < 1.
  const double sinTheta = std::sqrt(std::max(0.0, (1.0 - cosTheta) * (1.0 + cosTheta)));
  const double x = std::sqrt(std::max(0.0, (1.0 - sinA) * (1.0 + sinA))) / sinA;  // cot a
  const double y = clampd(-x * cosTheta / sinTheta, -1.0, 1.0);
  const double sy = sinTheta * std::sqrt(std::max(0.0, (1.0 - y) * (1.0 + y)));
  const double v = (cosTheta * std::acos(y) - x * sy) * sin2 + std::atan2(sy, x);
  return clampd(v, 0.0, kPi64 * sin2);
}

namespace {

/// The geometry shared by both lobe-over-cap quadratures: the angles of the cap axis and of the normal from the
/// lobe axis, the azimuth between them, and (findBreakpoints) the breakpoints in the lobe's polar angle where the
/// azimuth measure of (cap and hemisphere) is not smooth.
struct LobeCap {
  double cosA = 1, gl = 0, cgl = 1, sgl = 0, gn = 0, cgn = 1, sgn = 0, delta = 0;
  bool capAbove = true;  ///< the cap lies wholly above the horizon: no horizon arc
  double bp[12];
  int nb = 0;

  Vec3d R, L, N;  ///< unit lobe axis, cap axis, normal
  double a = 0;    ///< cap half-angle

  LobeCap(const double r[3], const double toLight[3], const double n[3], double halfAngle)
      : cosA(std::cos(halfAngle)),
        R(normalize(Vec3d{r[0], r[1], r[2]})),
        L(normalize(Vec3d{toLight[0], toLight[1], toLight[2]})),
        N(normalize(Vec3d{n[0], n[1], n[2]})),
        a(halfAngle) {
    // Cosine and sine of an angle between unit vectors are their dot product and the length of their cross.
    cgl = dot(R, L), sgl = length(cross(R, L));
    gl = std::atan2(sgl, cgl);
    capAbove = a < kHalfPi64 && dot(L, N) > std::sin(a);  // angle(L, N) < pi / 2 - a, as cosines
    if (!capAbove) {  // the normal enters only through the horizon arc
      cgn = dot(R, N), sgn = length(cross(R, N));
      gn = std::atan2(sgn, cgn);
      const Vec3d lp = L - R * dot(R, L), np = N - R * dot(R, N);
      delta = (length(lp) > 1e-12 && length(np) > 1e-12) ? angleBetween(lp, np) : 0.0;
    }
  }

  /// Share in [0, 1] of the circle of directions at polar angle theta (cos ct, sin st) about the lobe axis that is
  /// both inside the cap and above the horizon (closed form per circle); kPoly: arccos by acosPoly (2e-8 rad, a
  /// share error below 1e-8).
  template <bool kPoly = false>
  double fraction(double ct, double st) const {
    if (ct <= 0.0) return 0.0;
    const double hl = arcHalfWidth<kPoly>(ct * cgl, st * sgl, cosA);
    if (hl <= 0.0) return 0.0;
    const double phi = capAbove ? 2.0 * hl : arcOverlap(hl, arcHalfWidth<kPoly>(ct * cgn, st * sgn, 0.0), delta);
    return phi / (2.0 * kPi64);
  }

  /// Tangencies of the theta-circle with the cap boundary (|gl - a|, gl + a) and, when the horizon cuts the cap,
  /// with the horizon, and the polar angles of the points where the cap boundary crosses the horizon; clamped to
  /// [0, pi/2], sorted, unique.
  void findBreakpoints() {
    bp[nb++] = 0.0;
    bp[nb++] = kHalfPi64;
    bp[nb++] = std::fabs(gl - a);
    bp[nb++] = std::min(gl + a, 2.0 * kPi64 - gl - a);
    if (!capAbove) {
      bp[nb++] = std::fabs(kHalfPi64 - gn);
      const double c = dot(L, N), q = 1.0 - c * c;
      if (q > 1e-14) {
        const double xl = cosA / q, yn = -c * cosA / q;
        const Vec3d w0 = L * xl + N * yn;
        const double t2 = 1.0 - cosA * cosA / q;
        if (t2 > 0.0) {
          const Vec3d m = normalize(cross(L, N));
          const double t = std::sqrt(t2);
          bp[nb++] = angleBetween(R, w0 + m * t);
          bp[nb++] = angleBetween(R, w0 - m * t);
        }
      }
    }
    for (int i = 0; i < nb; ++i) bp[i] = clampd(bp[i], 0.0, kHalfPi64);
    std::sort(bp, bp + nb);
    nb = static_cast<int>(std::unique(bp, bp + nb) - bp);
  }
};

/// Whether the piece [lo, hi] of polar angles can meet the cap: outside [gl - a, gl + a] the fraction is 0.
bool pieceMeetsCap(const LobeCap& g, double a, double lo, double hi) {
  return hi > lo && hi > g.gl - a && lo < g.gl + a;
}

/// 1 - cos^(e+1) theta without cancellation: the lobe's mass within polar angle theta (theta in [0, pi/2]).
double lobeCdf(double e, double theta) {
  const double h = std::sin(0.5 * theta);
  return -std::expm1((e + 1.0) * std::log1p(-2.0 * h * h));
}

}  // namespace

double phongLobeOverCap(const double r[3], double e, const double toLight[3], double a, const double n[3],
                        double relTol) {
  a = clampd(a, 0.0, kPi64);
  if (a <= 0.0) return 0.0;
  LobeCap g(r, toLight, n, a);
  g.findBreakpoints();
  // Integrand over the lobe's polar angle theta: pdf(theta) sin(theta) times the azimuth share.
  auto f = [&](double theta) {
    const double ct = std::cos(theta);
    return ct <= 0.0 ? 0.0 : (e + 1.0) * std::pow(ct, e) * std::sin(theta) * g.fraction(ct, std::sin(theta));
  };
  // Each piece [lo, hi] by the smoothstep substitution theta = lo + (hi - lo)(3 s^2 - 2 s^3), which removes the
  // square-root behaviour of the azimuth measure at tangencies; then adaptive Gauss-Kronrod in s.
  auto piece = [&](double lo, double hi) {
    return [=, &f](double s) {
      const double w = hi - lo;
      return f(lo + w * s * s * (3.0 - 2.0 * s)) * w * 6.0 * s * (1.0 - s);
    };
  };
  double estimate = 0, estimateErr = 0;
  for (int i = 0; i + 1 < g.nb; ++i) {
    if (g.bp[i + 1] <= g.bp[i]) continue;
    double err = 0;
    estimate += gk15(piece(g.bp[i], g.bp[i + 1]), 0.0, 1.0, &err);
    estimateErr += err;
  }
  const double tol = std::max(relTol * std::fabs(estimate), 1e-16);
  if (estimateErr <= tol) return clampd(estimate, 0.0, 1.0);
  double total = 0;
  for (int i = 0; i + 1 < g.nb; ++i) {
    if (g.bp[i + 1] <= g.bp[i]) continue;
    total += adaptiveGk(piece(g.bp[i], g.bp[i + 1]), 0.0, 1.0, tol / (g.nb - 1), 0);
  }
  return clampd(total, 0.0, 1.0);
}

double phongLobeOverCapGauss(const double r[3], double e, const double toLight[3], double a, const double n[3],
                             int order) {
  a = clampd(a, 0.0, kPi64);
  if (a <= 0.0) return 0.0;
  LobeCap g(r, toLight, n, a);
  const GaussRule& rule = gaussRule(order);
  const double inv = 1.0 / (e + 1.0);
  // Gauss-Legendre in s of h(u(s)) u'(s) for the smoothstep u = lo + (hi - lo)(3 s^2 - 2 s^3).
  auto smoothGauss = [&](double lo, double hi, const auto& h) {
    double sum = 0;
    for (size_t k = 0; k < rule.x.size(); ++k) sum += rule.smoothW[k] * h(lo + (hi - lo) * rule.smoothX[k]);
    return sum * (hi - lo);
  };
  auto piece = [&](double lo, double hi) {
    if (!pieceMeetsCap(g, a, lo, hi)) return 0.0;
    if (hi < kHalfPi64) {
      // q = sqrt(1 - cos^(e+1) theta): the lobe's measure is d(q^2) = 2 q dq, flat for every exponent, and q is
      // analytic in theta about theta = 0 (q ~ theta sqrt((e+1)/2)), where 1 - cos^(e+1) alone has a square root.
      const double qLo = std::sqrt(lobeCdf(e, lo)), dq = std::sqrt(lobeCdf(e, hi)) - qLo;
      const size_t n = rule.x.size();
      double q[kMaxGaussOrder], ct[kMaxGaussOrder];
      for (size_t k = 0; k < n; ++k) {
        q[k] = qLo + dq * rule.smoothX[k];
        ct[k] = 1.0 - q[k] * q[k];
      }
      // cos theta = (1 - q^2)^(1/(e+1)) by exp and log (twice as fast as expm1 / log1p), all nodes at once: 1 - cos
      // theta then carries an absolute error ~1e-16, negligible against the rule's.
      powInPlace(ct, n, inv);
      double sum = 0;
      for (size_t k = 0; k < n; ++k) {
        const double omc = 1.0 - ct[k];
        sum += rule.smoothW[k] * 2.0 * q[k] * g.fraction<true>(ct[k], std::sqrt(std::max(0.0, omc * (1.0 + ct[k]))));
      }
      return sum * dq;
    }
    // The piece up to the lobe's horizon in theta itself: theta(q) has a branch point at q = 1 (theta = pi/2),
    // where the lobe's weight vanishes smoothly.
    return smoothGauss(lo, hi, [&](double theta) {
      const double ct = std::cos(theta), st = std::sin(theta);
      return ct <= 0.0 ? 0.0 : (e + 1.0) * std::pow(ct, e) * st * g.fraction<true>(ct, st);
    });
  };
  if (g.capAbove) {
    // No horizon: one piece where the theta-circle crosses the cap's boundary; inside it, when the cap holds the
    // lobe axis, every circle lies wholly in the cap and the lobe's mass there is in closed form.
    const double lo = std::fabs(g.gl - a), hi = std::min(g.gl + a, kHalfPi64);
    return clampd((g.gl < a ? lobeCdf(e, lo) : 0.0) + (hi > lo ? piece(lo, hi) : 0.0), 0.0, 1.0);
  }
  g.findBreakpoints();
  double total = 0;
  for (int i = 0; i + 1 < g.nb; ++i) total += piece(g.bp[i], g.bp[i + 1]);
  return clampd(total, 0.0, 1.0);
}

}  // namespace ct
