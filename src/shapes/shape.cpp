#include "shapes/shape.h"

#include "accel/ray_accel.h"
#include "scene/mesh_topology.h"

namespace ct {

void Shape::rayHit(const Ray& ray, float t, uint32_t prim, Vec2 /*uv*/, SurfaceHit& hit) const {
  pointHit(ray.origin + ray.dir * t, prim, hit);
}

void Shape::occludeN(const Ray* rays, int n, bool* blocked) const {
  for (int i = 0; i < n; ++i)
    if (!blocked[i] && intersect(rays[i].origin, rays[i].dir, rays[i].tMin, rays[i].tMax) >= 0) blocked[i] = true;
}

namespace {

/// One table row: every object of one scene vector, made by its shape's constructor.
template <class Data, class Make>
void addAll(ShapeList& shapes, const std::vector<Data>& objects, Make make) {
  for (const Data& d : objects) shapes.push_back(make(d));
}

}  // namespace

ShapeList makeShapes(const Scene& scene) {
  ShapeList shapes;
  // The parts of a surface of several meshes share its topology, each with its first triangle in the joined mesh.
  std::vector<std::shared_ptr<const SurfaceTopology>> surfaceOf(scene.meshes.size());
  std::vector<uint32_t> firstTriangle(scene.meshes.size(), 0);
  for (const std::vector<size_t>& parts : meshSurfaces(scene)) {
    if (parts.size() < 2) continue;
    std::vector<const Mesh*> meshes;
    for (const size_t m : parts) meshes.push_back(&scene.meshes[m]);
    const auto surface = std::make_shared<const SurfaceTopology>(joinMeshes(meshes));
    uint32_t first = 0;
    for (const size_t m : parts) {
      surfaceOf[m] = surface;
      firstTriangle[m] = first;
      first += uint32_t(scene.meshes[m].triangles.size());
    }
  }
  for (size_t m = 0; m < scene.meshes.size(); ++m)
    shapes.push_back(makeTriangleMeshShape(scene.meshes[m], surfaceOf[m], firstTriangle[m]));
  addAll(shapes, scene.spheres, makeSphereShape);
  addAll(shapes, scene.planes, makePlaneShape);
  return shapes;
}

std::vector<bool> shapesOfMeshes(const Scene& scene, const std::vector<bool>& meshes) {
  std::vector<bool> shapes;
  for (size_t m = 0; m < meshes.size() && m < scene.meshes.size(); ++m) {
    if (!meshes[m]) continue;
    const uint32_t i = shapeIndexOfMesh(m);
    if (shapes.size() <= i) shapes.resize(i + 1, false);
    shapes[i] = true;
  }
  return shapes;
}

}  // namespace ct
