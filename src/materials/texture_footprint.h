// Where a shading point lies in its mesh's texture, and how much of the texture its cone or ray covers there.
#pragma once

#include <optional>

#include "materials/texture.h"
#include "render/shading_point.h"

namespace ct {

/// The texture footprint of a shading point on a shape with texture coordinates (Shape::uvChart of the hit
/// primitive): (s, t) from the chart at sp.p (so cone hits and ray hits are treated alike), and the two axes of the
/// footprint sp.footprint (a width across sp.wo) projected onto the chart's plane along sp.wo and mapped through the
/// chart's Jacobian d(s, t)/dp. Grazing views are limited to |cos| >= 1/64, where the footprint is so long that the
/// texture's coarsest MIP level answers anyway. nullopt for shapes without coordinates (today spheres, planes and
/// meshes without them).
std::optional<TextureFootprint> textureFootprint(const ShadingPoint& sp);

/// The footprint covering a whole texture once: its mean colour, for surfaces without texture coordinates.
inline TextureFootprint wholeTexture() { return {{0.5f, 0.5f}, {1, 0}, {0, 1}}; }

}  // namespace ct
