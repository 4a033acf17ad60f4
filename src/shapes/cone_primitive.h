// The cone BVH's primitive: a compact tagged record. Its kind picks one of the fast paths (triangles and spheres,
// drawn inline per primitive) or the shape's own virtual drawing; that dispatch lives in shapes/primitive_draw.h
// alone.
#pragma once

#include <cstdint>

#include "core/math.h"

namespace ct {

/// One bounded primitive as the cone tracer needs it, stored in leaf order for cache locality.
struct ConePrimitive {
  enum class Kind : uint8_t {
    Triangle,  ///< v0, v1, v2 the vertices (world)
    Sphere,    ///< v0 the centre, v1.x the radius
    Shape,     ///< any other shape: v0, v1 its box's corners; drawn by the Shape's virtual calls
  };
  Kind kind = Kind::Triangle;
  /// The triangle lies in a closed, consistently oriented part of its mesh (closedParts): a shadow cone may skip it
  /// when it faces the apex.
  bool closedPart = false;
  uint32_t object = 0;  ///< the shape's index (makeShapes order)
  uint32_t prim = 0;    ///< primitive within the shape (triangle index; 0 for spheres)
  Vec3 v0, v1, v2;

  /// World-space bounding box of the primitive.
  Bounds3 bounds() const {
    Bounds3 b;
    switch (kind) {
      case Kind::Sphere: {
        const Vec3 r{v1.x, v1.x, v1.x};
        b.lo = v0 - r;
        b.hi = v0 + r;
        break;
      }
      case Kind::Triangle:
        b.lo = vmin(v0, vmin(v1, v2));
        b.hi = vmax(v0, vmax(v1, v2));
        break;
      case Kind::Shape:
        b.lo = v0;
        b.hi = v1;
        break;
    }
    return b;
  }
};
static_assert(sizeof(ConePrimitive) == 48, "the BVH's leaves stay compact: one record per primitive, no pointer");

}  // namespace ct
