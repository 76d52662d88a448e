// renderer/image.h: a rendered frame: float RGBA beauty (linear colour, alpha = geometry
// coverage) plus the AOVs that were asked for (empty vectors otherwise).
// Row-major, top row first; pixel (x, y) at index y * width + x. Plain value type.
//   depth        distance from the camera along its view axis to the nearest surface any of the
//                pixel's samples hit, metres; +infinity where no sample hits geometry
//   normal       world-space unit shading normal, averaged over the samples that hit (0 if none)
//   albedo       base colour averaged over all samples (misses count as 0)
//   object_id    1 + the object id of the nearest hit (the same sample as depth): the mesh index,
//                or meshes.size() + instance index for an instance hit; 0 for background
//   material_id  1 + material index of that hit, 0 for background
#pragma once

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <vector>

namespace renderer {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<glm::vec4> pixels;
  std::vector<float> depth;
  std::vector<glm::vec3> normal, albedo;
  std::vector<float> object_id, material_id;

  Image() = default;
  Image(int w, int h) : width(w), height(h), pixels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h)) {}
  glm::vec4& at(int x, int y) { return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)]; }
  const glm::vec4& at(int x, int y) const { return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)]; }
};

}  // namespace renderer
