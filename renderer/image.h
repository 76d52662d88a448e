// renderer/image.h: a float RGBA frame buffer (linear colour, alpha = geometry coverage).
// Row-major, top row first; pixel (x, y) at index y * width + x. Plain value type.
#pragma once

#include <glm/vec4.hpp>

#include <vector>

namespace renderer {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<glm::vec4> pixels;

  Image() = default;
  Image(int w, int h) : width(w), height(h), pixels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h)) {}
  glm::vec4& at(int x, int y) { return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)]; }
  const glm::vec4& at(int x, int y) const { return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)]; }
};

}  // namespace renderer
