// scenes/mesh_builder.h: appends primitive shapes to a renderer::Mesh (world space, metres).
// Triangles wind counter-clockwise seen from outside; smooth shapes get per-vertex normals,
// flat ones (boxes) get duplicated vertices with face normals, so a mesh is either fully with
// normals or fully without — every function here adds normals. Segment counts are clamped to
// sensible minimums (3 around, 2 rings).
#pragma once

#include "renderer/scene_desc.h"

namespace scenes {

// Axis-aligned box [lo, hi]; `bottom` false leaves out the face at lo.y (it rests on something).
void add_box(renderer::Mesh& m, const glm::vec3& lo, const glm::vec3& hi, bool bottom = false);
// UV sphere with `segments` around y and `rings` from pole to pole.
void add_sphere(renderer::Mesh& m, const glm::vec3& centre, float radius, int segments, int rings);
// Icosphere: the icosahedron subdivided `level` times (20 * 4^level triangles).
void add_icosphere(renderer::Mesh& m, const glm::vec3& centre, float radius, int level);
// Vertical cylinder from base centre `base` up by `height`, with a flat top cap.
void add_cylinder(renderer::Mesh& m, const glm::vec3& base, float radius, float height, int segments);

}  // namespace scenes
