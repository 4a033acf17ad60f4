// The one dispatch over ConePrimitive kinds: the cone tracers' per-primitive inner loops call these, which inline
// the triangle and sphere fast paths and hand any other shape's primitives to its virtual drawing.
#pragma once

#include "shapes/shape.h"
#include "shapes/sphere.h"
#include "shapes/triangle_mesh.h"

namespace ct {

/// Shape::drawShadow for a cone-BVH primitive of `shapes` (makeShapes order).
inline std::optional<bool> drawPrimitiveShadow(const ConePrimitive& p, const ShapeList& shapes, const Cone& cone,
                                               ConeBuffer& buffer) {
  switch (p.kind) {
    case ConePrimitive::Kind::Triangle: return TriangleMeshShape::drawPrimitiveShadow(p, cone, buffer);
    case ConePrimitive::Kind::Sphere: return SphereShape::drawPrimitiveShadow(p, cone, buffer);
    case ConePrimitive::Kind::Shape: break;
  }
  return shapes[p.object]->drawShadow(p.prim, cone, buffer);
}

/// Shape::drawSurface for a cone-BVH primitive of `shapes`, drawn as item {p.object, p.prim}.
inline bool drawPrimitiveSurface(const ConePrimitive& p, const ShapeList& shapes, const Cone& cone,
                                 SurfaceBuffer& buffer, int ownSide) {
  const SurfaceItem item{p.object, p.prim};
  switch (p.kind) {
    case ConePrimitive::Kind::Triangle:
      return TriangleMeshShape::drawPrimitiveSurface(p, cone, buffer, item, ownSide);
    case ConePrimitive::Kind::Sphere: return SphereShape::drawPrimitiveSurface(p, cone, buffer, item);
    case ConePrimitive::Kind::Shape: break;
  }
  return shapes[p.object]->drawSurface(p.prim, cone, buffer, item, ownSide);
}

}  // namespace ct
