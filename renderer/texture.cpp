#include "renderer/texture.h"

#include "renderer/error.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace renderer {
namespace {

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

int wrap(int i, int n, Wrap w) {
  switch (w) {
    case Wrap::kClamp: return std::clamp(i, 0, n - 1);
    case Wrap::kMirror: {
      const int period = 2 * n;
      int m = ((i % period) + period) % period;
      return m < n ? m : period - 1 - m;
    }
    case Wrap::kRepeat: break;
  }
  return ((i % n) + n) % n;
}

}  // namespace

Texture Texture::from_8bit(int width, int height, int channels, std::span<const std::uint8_t> bytes, bool srgb, Wrap wrap_s,
                           Wrap wrap_t) {
  if (width < 1 || height < 1 || channels < 1 || channels > 4 ||
      bytes.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * static_cast<std::size_t>(channels)) {
    throw Error("texture: inconsistent size " + std::to_string(width) + "x" + std::to_string(height) + "x" + std::to_string(channels));
  }
  std::array<float, 256> lut{};
  for (int i = 0; i < 256; ++i) lut[static_cast<std::size_t>(i)] = srgb ? srgb_to_linear(i / 255.0f) : i / 255.0f;
  // Decode to linear floats (alpha is never sRGB-encoded) and build from those.
  std::vector<float> texels(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    const bool alpha = channels == 4 && i % 4 == 3;
    texels[i] = alpha ? bytes[i] / 255.0f : lut[bytes[i]];
  }
  return from_float(width, height, channels, texels, wrap_s, wrap_t);
}

Texture Texture::from_float(int width, int height, int channels, std::span<const float> texels, Wrap wrap_s, Wrap wrap_t) {
  if (width < 1 || height < 1 || channels < 1 || channels > 4 ||
      texels.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * static_cast<std::size_t>(channels)) {
    throw Error("texture: inconsistent size " + std::to_string(width) + "x" + std::to_string(height) + "x" + std::to_string(channels));
  }
  Texture t;
  t.wrap_s_ = wrap_s;
  t.wrap_t_ = wrap_t;
  Level base{width, height, std::vector<glm::vec4>(static_cast<std::size_t>(width) * static_cast<std::size_t>(height))};
  const auto ch = static_cast<std::size_t>(channels);
  for (std::size_t i = 0; i < base.texels.size(); ++i) {
    const float* p = texels.data() + i * ch;
    auto clean = [](float v) { return std::isfinite(v) ? std::max(v, 0.0f) : 0.0f; };
    glm::vec4 c(clean(p[0]), clean(p[0]), clean(p[0]), 1.0f);
    if (channels >= 2) c.g = clean(p[1]);
    if (channels >= 3) c.b = clean(p[2]);
    if (channels == 2) c.b = 0.0f;
    if (channels == 4) c.a = clean(p[3]);
    base.texels[i] = c;
  }
  t.levels_.push_back(std::move(base));
  t.build_mips();
  return t;
}

Texture Texture::load(const std::string& path, Wrap wrap_s, Wrap wrap_t) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw Error(path + ": cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec spec = in->spec();
  const int channels = std::min(spec.nchannels, 4);
  if (spec.width < 1 || spec.height < 1 || channels < 1) throw Error(path + ": empty image");
  std::vector<float> px(static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height) * static_cast<std::size_t>(channels));
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, px.data())) throw Error(path + ": cannot read pixels: " + in->geterror());
  if (spec.format.basetype == OIIO::TypeDesc::UINT8) {
    for (std::size_t i = 0; i < px.size(); ++i) {
      if (channels == 4 && i % 4 == 3) continue;
      px[i] = srgb_to_linear(px[i]);
    }
  }
  return from_float(spec.width, spec.height, channels, px, wrap_s, wrap_t);
}

void Texture::build_mips() {
  // MIP levels with OpenImageIO.
  Texture& t = *this;
  while (t.levels_.back().width > 1 || t.levels_.back().height > 1) {
    const Level& prev = t.levels_.back();
    const int w = std::max(1, prev.width / 2), h = std::max(1, prev.height / 2);
    OIIO::ImageBuf src(OIIO::ImageSpec(prev.width, prev.height, 4, OIIO::TypeDesc::FLOAT),
                       const_cast<glm::vec4*>(prev.texels.data()));
    OIIO::ImageBuf dst = OIIO::ImageBufAlgo::resize(src, "box", 0.0f, OIIO::ROI(0, w, 0, h, 0, 1, 0, 4));
    if (dst.has_error()) throw Error("texture: MIP level: " + dst.geterror());
    Level next{w, h, std::vector<glm::vec4>(static_cast<std::size_t>(w) * static_cast<std::size_t>(h))};
    dst.get_pixels(OIIO::ROI(0, w, 0, h, 0, 1, 0, 4), OIIO::TypeDesc::FLOAT, next.texels.data());
    t.levels_.push_back(std::move(next));
  }
}

glm::vec4 Texture::bilinear(const Level& l, const glm::vec2& uv) const {
  const float x = uv.x * static_cast<float>(l.width) - 0.5f, y = uv.y * static_cast<float>(l.height) - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  const float ax = x - fx, ay = y - fy;
  const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
  auto at = [&](int i, int j) {
    return l.texels[static_cast<std::size_t>(wrap(j, l.height, wrap_t_)) * static_cast<std::size_t>(l.width) +
                    static_cast<std::size_t>(wrap(i, l.width, wrap_s_))];
  };
  return (1 - ay) * ((1 - ax) * at(x0, y0) + ax * at(x0 + 1, y0)) + ay * ((1 - ax) * at(x0, y0 + 1) + ax * at(x0 + 1, y0 + 1));
}

glm::vec4 Texture::sample(const glm::vec2& uv_in, float lod) const {
  if (levels_.empty()) return glm::vec4(1.0f);
  glm::vec2 uv = uv_in;
  if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) uv = glm::vec2(0.0f);
  // Keep coordinates small so float texel arithmetic stays exact enough (repeat is periodic).
  if (wrap_s_ == Wrap::kRepeat) uv.x -= std::floor(uv.x);
  if (wrap_t_ == Wrap::kRepeat) uv.y -= std::floor(uv.y);
  const float max_lod = static_cast<float>(levels_.size() - 1);
  lod = std::isfinite(lod) ? std::clamp(lod, 0.0f, max_lod) : 0.0f;
  const auto l0 = static_cast<std::size_t>(lod);
  const float f = lod - static_cast<float>(l0);
  const glm::vec4 a = bilinear(levels_[l0], uv);
  if (f <= 0.0f || l0 + 1 >= levels_.size()) return a;
  return (1.0f - f) * a + f * bilinear(levels_[l0 + 1], uv);
}

}  // namespace renderer
