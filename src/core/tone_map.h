// The look of display images: an exposure scale and a tone curve from linear radiance to display values in [0, 1].
// Applied to PNG output only; EXR files keep the renderer's linear radiance.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/color.h"

namespace ct {

enum class ToneCurve { Clamp, Aces, Filmic };

/// "clamp", "aces", "filmic": the names of the CLI flag and the scene key, in enum order.
const std::vector<std::string>& toneCurveNames();
const char* toString(ToneCurve c);
/// Parses a name of toneCurveNames(); nullopt for anything else.
std::optional<ToneCurve> parseToneCurve(const std::string& s);

/// Largest |exposure| accepted (EV); 2^64 already maps any visible radiance to white.
inline constexpr float kMaxExposureEv = 64;

struct Look {
  float exposureEv = 0;  ///< radiance is scaled by 2^exposureEv before the curve
  ToneCurve curve = ToneCurve::Clamp;
  bool isIdentity() const { return exposureEv == 0 && curve == ToneCurve::Clamp; }
};

/// The tone curve at a linear value x (after exposure), giving a display-linear value in [0, 1] (NaN -> 0):
///  clamp:  min(max(x, 0), 1)
///  aces:   K. Narkowicz's fit of the ACES RRT+ODT (2015): x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14), clamped
///  filmic: J. Hable's Uncharted 2 curve (2010) H(x) / H(11.2), H(x) = (x (A x + C B) + D E) / (x (A x + B) + D F) - E / F
///          with A = 0.15, B = 0.50, C = 0.10, D = 0.20, E = 0.02, F = 0.30; white point 11.2 maps to 1
float toneCurve(ToneCurve c, float x);

/// Exposure then curve, per channel: toneCurve(curve, 2^exposureEv * c).
Color applyLook(const Look& look, const Color& c);

}  // namespace ct
