// Pictures of cone buffers for the debug view (the paper's Figures 6 and 7).
#pragma once

#include "cone/cone_buffer.h"
#include "io/image.h"

namespace ct {

/// The shadow cone buffer magnified `magnify` times, row 0 of the image = the buffer's top row (+y in the cone's
/// frame): uncovered light pixels warm white, covered light pixels dark blue, pixels outside the light's disc
/// dark grey, with a thin grid line between buffer pixels when magnify >= 4.
Image shadowBufferImage(const ConeBuffer& buffer, int magnify);

/// Draws the world segment a-b as seen in `view` (its part in front of the near plane) into an image made by
/// shadowBufferImage with the same magnification, in `colour`.
void drawViewSegment(Image& image, const ConeView& view, int magnify, const Vec3& a, const Vec3& b, const Color& colour);

}  // namespace ct
