// scenes/pattern_bake.h: procedural materials (renderer::Pattern grid and windows) baked to a
// texture and uvs, for formats that cannot carry them (glTF: scenes::write_gltf uses this).
//
//   scenes::PatternBaker baker(scene);
//   for (each world-space mesh) if (baker.bakes(mesh.material)) mesh = baker.bake(mesh);
//   renderer::Texture t = baker.texture(material);   // after every mesh: windows fill an atlas
//
// Which materials: those with a pattern, no base colour texture (the bake takes that slot) and
// a free uv set, the set uv_set(): 0 unless another of the material's maps reads set 0, then 1
// (both read: not baked). Drawn with base colour factor 1 (alpha: base_alpha) and texture() on
// that set, a baked mesh looks as the procedural one: the texels are renderer::surface_albedo at
// their centres, so only 8-bit storage and MIP filtering (which softens edges) differ.
// - kGrid: uv = ((x - offset) / scale, (z - offset) / scale) from the world position, one period
//   of the grid per tile, REPEAT wrap. The uvs are a function of the position: vertices and
//   triangles stay as they are. The tile is N x N texels, N the smallest power of two in
//   [64, 1024] with lines at least 1.5 texels wide, so that thin lines survive.
// - kWindows, with surface_albedo's rules: a triangle whose shading normal at its centroid has
//   |n.y| > 0.5 (roofs, floors) is base colour; the others have cells of scale x scale_y along
//   h (z when |n.x| > |n.z|, else x) and y, the ground floor (y < scale_y) base colour, and a
//   glass brightness per window (a hash of the cell and of the whole metre across the face, the
//   other horizontal axis). The texture is an atlas of 16 x 17 tiles of 32 x 32 texels, CLAMP
//   wrap: tile 0 the base colour, then one window cell per distinct glass colour, in the order
//   met. Vertical triangles are clipped at the cell boundaries (h = i scale, y = j scale_y and
//   the whole metres across); each piece has its own vertices with u = (column + fx) / 16,
//   v = (row + 1 - fy) / 17, (fx, fy) in [0, 1] its place in the cell (v grows downwards, as in
//   glTF). Base-colour triangles and pieces sample the centre of tile 0. Where a cell boundary
//   crosses an edge, the point is computed from the edge's ends in a fixed order, so both
//   triangles of a shared edge get the same one (no cracks); a new vertex's attributes are
//   interpolated (normals and tangents renormalised, tangent handedness from the triangle's
//   first vertex). Exact for flat faces; a curved mesh is classified per triangle.
// Errors: renderer::Error for a triangle indexing past the vertex count or one that would need
// more than 2^20 pieces.
#pragma once

#include "renderer/scene_desc.h"
#include "renderer/texture.h"

#include <glm/vec3.hpp>

#include <cstdint>
#include <vector>

namespace scenes {

class PatternBaker {
 public:
  // Keeps a reference to scene.materials: the scene must outlive the baker.
  explicit PatternBaker(const renderer::SceneDesc& scene);

  // Whether material `m` is baked (see the header comment); false for an out-of-range index.
  bool bakes(std::uint32_t m) const;
  // The uv set (0 or 1) the bake writes for a baked material.
  int uv_set(std::uint32_t m) const;
  // `mesh` (in world space; its material is baked) with the bake's uvs in uv_set(), its other
  // attributes kept (see the header comment for where vertices are split and triangles cut).
  renderer::Mesh bake(const renderer::Mesh& mesh);
  // The texture of a baked material: sRGB colours, linear in memory. For kWindows, complete
  // only once every mesh of the material has been baked.
  renderer::Texture texture(std::uint32_t m) const;

  // One window cell in world space: the face's horizontal axis (0: x, 2: z), the cell (i, j)
  // along it and up, and the whole metre k across the face.
  struct Cell {
    int axis = 0;
    int i = 0, j = 0, k = 0;
  };

 private:
  struct Entry {
    int uv_set = -1;                // -1: not baked
    std::vector<glm::vec3> glass;   // kWindows: the glass colour of atlas tile t + 1, the key
    std::vector<Cell> cells;        // kWindows: a cell of that colour, whose texels tile t + 1 holds
  };
  int window_tile(std::uint32_t m, const Cell& cell);
  renderer::Mesh bake_windows(const renderer::Mesh& mesh);

  const std::vector<renderer::Material>& materials_;
  std::vector<Entry> entries_;
};

}  // namespace scenes
