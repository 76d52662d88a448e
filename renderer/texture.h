// renderer/texture.h: an RGBA image texture with a MIP pyramid and trilinear filtering.
//
//   renderer::Texture t = renderer::Texture::from_rgba8_srgb(w, h, bytes, Wrap::kRepeat, Wrap::kRepeat);
//   glm::vec4 c = t.sample({u, v}, lod);   // linear colour; lod 0 = full resolution
//
// The pyramid (each level half the previous, down to 1 x 1) is built with OpenImageIO's
// ImageBufAlgo::resize (box filter). sample() interpolates bilinearly within the two levels
// around `lod` and linearly between them (trilinear); wrap modes follow glTF samplers
// (repeat, clamp to edge, mirrored repeat). Immutable and thread-safe after construction.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace renderer {

enum class Wrap : std::uint8_t { kRepeat, kClamp, kMirror };

class Texture {
 public:
  Texture() = default;
  // 8-bit RGBA (or RGB / RG / R when channels < 4, alpha then 1) in sRGB encoding for colour
  // channels (decoded to linear), alpha linear. width, height >= 1; bytes.size() ==
  // width * height * channels.
  static Texture from_8bit(int width, int height, int channels, std::span<const std::uint8_t> bytes, bool srgb, Wrap wrap_s,
                           Wrap wrap_t);
  // Linear float texels, 1 to 4 channels (missing ones as from_8bit); same size rules.
  static Texture from_float(int width, int height, int channels, std::span<const float> texels, Wrap wrap_s, Wrap wrap_t);
  // Reads an image file (EXR, HDR, PNG, ... through OpenImageIO) as linear float; 8-bit
  // formats are taken as sRGB. Throws renderer::Error naming the file.
  static Texture load(const std::string& path, Wrap wrap_s, Wrap wrap_t);

  int width() const { return levels_.empty() ? 0 : levels_[0].width; }
  int height() const { return levels_.empty() ? 0 : levels_[0].height; }
  int level_count() const { return static_cast<int>(levels_.size()); }
  bool empty() const { return levels_.empty(); }
  // The full-resolution texels (linear RGBA; row-major, top row first; width() x height()) and
  // the wrap modes, e.g. to write the texture back out. Empty when empty().
  std::span<const glm::vec4> texels() const { return levels_.empty() ? std::span<const glm::vec4>() : std::span<const glm::vec4>(levels_[0].texels); }
  Wrap wrap_s() const { return wrap_s_; }
  Wrap wrap_t() const { return wrap_t_; }

  // uv in texture space (glTF: (0, 0) top-left of the image, v down); lod in levels, clamped.
  glm::vec4 sample(const glm::vec2& uv, float lod) const;

 private:
  struct Level {
    int width = 0, height = 0;
    std::vector<glm::vec4> texels;
  };
  glm::vec4 bilinear(const Level& l, const glm::vec2& uv) const;
  void build_mips();
  std::vector<Level> levels_;
  Wrap wrap_s_ = Wrap::kRepeat, wrap_t_ = Wrap::kRepeat;
};

}  // namespace renderer
