// renderer/texture.h: an RGBA image texture with a MIP pyramid and trilinear filtering.
//
//   renderer::Texture t = renderer::Texture::from_8bit(w, h, 4, bytes, /*srgb=*/true, Wrap::kRepeat, Wrap::kRepeat);
//   glm::vec4 c = t.sample({u, v}, lod);   // linear colour; lod 0 = full resolution
//
// Storage follows the source: 8-bit images stay 8-bit RGBA (4 bytes a texel, decoded to linear
// by a 256-entry table on each fetch: sRGB for colour channels, alpha always linear), float
// images are linear float RGBA. The pyramid (each level half the previous, rounded down, to
// 1 x 1) is built once, in parallel: each texel the exact area average (box filter) of the
// texels under it, in linear float from the level above (8-bit level 0 decoded on the fly,
// later levels from the unrounded float level); for 8-bit textures each level is then stored
// as the nearest 8-bit code (in linear terms), as GPUs store sRGB8 MIP chains. The result does
// not depend on the thread count. sample() interpolates bilinearly within the two levels around `lod` and
// linearly between them (trilinear); wrap modes follow glTF samplers (repeat, clamp to edge,
// mirrored repeat). Immutable and thread-safe after construction; copies share the texels.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace renderer {

enum class Wrap : std::uint8_t { kRepeat, kClamp, kMirror };

struct TextureCodec;  // 8-bit codes to linear values and back (texture.cpp)

class Texture {
 public:
  Texture() = default;
  // 8-bit RGBA (or RGB / RG / R when channels < 4, alpha then 1) in sRGB encoding for colour
  // channels (decoded to linear), alpha linear. width, height >= 1; bytes.size() ==
  // width * height * channels. Stored as 8-bit.
  static Texture from_8bit(int width, int height, int channels, std::span<const std::uint8_t> bytes, bool srgb, Wrap wrap_s,
                           Wrap wrap_t);
  // The same for 4-channel bytes, taken over without a copy (rgba.size() == width * height * 4).
  static Texture from_rgba8(int width, int height, std::vector<std::uint8_t> rgba, bool srgb, Wrap wrap_s, Wrap wrap_t);
  // Linear float texels, 1 to 4 channels (missing ones as from_8bit); same size rules. Negative
  // and non-finite values become 0.
  static Texture from_float(int width, int height, int channels, std::span<const float> texels, Wrap wrap_s, Wrap wrap_t);
  // Reads an image file (EXR, HDR, PNG, ... through OpenImageIO) as linear float; 8-bit
  // formats are taken as sRGB. Throws renderer::Error naming the file.
  static Texture load(const std::string& path, Wrap wrap_s, Wrap wrap_t);

  int width() const { return data_ ? data_->levels[0].width : 0; }
  int height() const { return data_ ? data_->levels[0].height : 0; }
  int level_count() const { return data_ ? static_cast<int>(data_->levels.size()) : 0; }
  bool empty() const { return !data_; }
  // Bytes held by the pyramid (all levels), e.g. to report memory use.
  std::size_t bytes() const;
  // The full-resolution texel (x, y) as linear RGBA (row-major, top row first; 0 <= x <
  // width(), 0 <= y < height()), e.g. to write the texture back out. Not for empty textures.
  glm::vec4 texel(int x, int y) const { return fetch(data_->levels[0], x, y); }
  // The full-resolution level's bytes (RGBA, 4 a texel) of an 8-bit texture, as given; empty
  // for float and empty textures.
  std::span<const std::uint8_t> rgba8() const {
    return data_ ? std::span<const std::uint8_t>(data_->levels[0].rgba8) : std::span<const std::uint8_t>();
  }
  // Whether the 8-bit colour channels are sRGB-decoded (false for linear and float textures).
  bool srgb() const;
  Wrap wrap_s() const { return wrap_s_; }
  Wrap wrap_t() const { return wrap_t_; }

  // uv in texture space (glTF: (0, 0) top-left of the image, v down); lod in levels, clamped.
  // An empty texture samples as 1.
  glm::vec4 sample(const glm::vec2& uv, float lod) const;

 private:
  struct Level {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba8;  // 8-bit textures: 4 bytes a texel
    std::vector<glm::vec4> rgba32f;   // float textures
  };
  struct Pyramid {
    std::vector<Level> levels;
    const TextureCodec* codec = nullptr;  // 8-bit: the codes of R, G, B (sRGB or linear)
    const TextureCodec* alpha = nullptr;  // and of alpha (linear, code / 255)
  };
  static Texture build(Level base, const TextureCodec* codec, Wrap wrap_s, Wrap wrap_t);
  glm::vec4 fetch(const Level& l, int x, int y) const;
  glm::vec4 bilinear(const Level& l, const glm::vec2& uv) const;
  std::shared_ptr<const Pyramid> data_;
  Wrap wrap_s_ = Wrap::kRepeat, wrap_t_ = Wrap::kRepeat;
};

}  // namespace renderer
