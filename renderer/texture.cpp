#include "renderer/texture.h"

#include "renderer/error.h"
#include "renderer/portable_math.h"
#include "portable/math.h"

#include <OpenImageIO/imageio.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace renderer {
namespace {

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : portable::pow((c + 0.055f) / 1.055f, 2.4f); }

}  // namespace

// Decoding of 8-bit codes to linear values, and back to the nearest code.
struct TextureCodec {
  static constexpr int kBuckets = 4096;  // finer than the smallest code step (1 / (255 x 12.92))
  std::array<float, 256> decode{};       // ascending, decode[0] = 0
  std::array<std::uint8_t, kBuckets> below{};  // the last code whose value is <= bucket's start
  explicit TextureCodec(bool srgb) {
    for (int i = 0; i < 256; ++i) {
      const float c = static_cast<float>(i) / 255.0f;
      decode[static_cast<std::size_t>(i)] = srgb ? srgb_to_linear(c) : c;
    }
    int code = 0;
    for (int b = 0; b < kBuckets; ++b) {
      while (code < 255 && decode[static_cast<std::size_t>(code) + 1] <= static_cast<float>(b) / kBuckets) ++code;
      below[static_cast<std::size_t>(b)] = static_cast<std::uint8_t>(code);
    }
  }
  // The code whose value is nearest to v (ties to the lower code; below 0 or NaN: 0).
  std::uint8_t nearest(float v) const {
    if (!(v > 0.0f)) return 0;
    if (v >= 1.0f) return 255;
    std::size_t c = below[static_cast<std::size_t>(v * kBuckets)];
    while (c < 255 && decode[c + 1] <= v) ++c;  // at most one code per bucket
    return static_cast<std::uint8_t>(c < 255 && decode[c + 1] - v < v - decode[c] ? c + 1 : c);
  }
};
struct Codecs {
  TextureCodec srgb{true}, linear{false};
};
const Codecs& codecs() {
  static const Codecs c;
  return c;
}

namespace {


// The source texels under destination texel d of a box filter from n texels down to m: the
// interval [d n / m, (d + 1) n / m) and each texel's share of it (weights sum to 1; at most 3
// texels, as n / m < 3). Integer overlaps over n: exact and the same on every machine.
struct BoxTaps {
  int first = 0, count = 0;
  float weight[3] = {};
};
BoxTaps box_taps(int d, int n, int m) {
  BoxTaps b;
  const long lo = static_cast<long>(d) * n, hi = static_cast<long>(d + 1) * n;  // in units of 1 / m texels
  b.first = static_cast<int>(lo / m);
  for (int s = b.first; s < n && static_cast<long>(s) * m < hi && b.count < 3; ++s) {
    const long overlap = std::min(static_cast<long>(s + 1) * m, hi) - std::max(static_cast<long>(s) * m, lo);
    b.weight[b.count++] = static_cast<float>(overlap) / static_cast<float>(n);
  }
  return b;
}

// fn(i) for i in [0, n), in parallel (each i independent: the result does not depend on threads).
template <typename Fn>
void for_each_texel(std::size_t n, const Fn& fn) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) fn(i);
  });
}

// The next MIP level of a w x h level whose linear texels texel(x, y) returns: half the size
// (at least 1), each texel the area average of the texels under it (a box filter).
template <typename Texel>
std::vector<glm::vec4> downsample(int w, int h, const Texel& texel) {
  const int nw = std::max(1, w / 2), nh = std::max(1, h / 2);
  std::vector<BoxTaps> tx(static_cast<std::size_t>(nw));
  for (int x = 0; x < nw; ++x) tx[static_cast<std::size_t>(x)] = box_taps(x, w, nw);
  std::vector<glm::vec4> out(static_cast<std::size_t>(nw) * static_cast<std::size_t>(nh));
  tbb::parallel_for(0, nh, [&](int y) {
    const BoxTaps ty = box_taps(y, h, nh);
    for (int x = 0; x < nw; ++x) {
      const BoxTaps& bx = tx[static_cast<std::size_t>(x)];
      glm::vec4 sum(0.0f);
      for (int j = 0; j < ty.count; ++j) {
        glm::vec4 row(0.0f);
        for (int i = 0; i < bx.count; ++i) row += bx.weight[i] * texel(bx.first + i, ty.first + j);
        sum += ty.weight[j] * row;
      }
      out[static_cast<std::size_t>(y) * static_cast<std::size_t>(nw) + static_cast<std::size_t>(x)] = sum;
    }
  });
  return out;
}

int wrap(int i, int n, Wrap w) {
  if (i >= 0 && i < n) return i;  // the common case, for every mode
  switch (w) {
    case Wrap::kClamp: return std::clamp(i, 0, n - 1);
    case Wrap::kMirror: {
      const int period = 2 * n;
      int m = ((i % period) + period) % period;
      return m < n ? m : period - 1 - m;
    }
    case Wrap::kRepeat: break;
  }
  if (i >= -n && i < 2 * n) return i < 0 ? i + n : i - n;  // one period off, as sample()'s coordinates are
  return ((i % n) + n) % n;
}

void check_size(int width, int height, int channels, std::size_t size) {
  if (width < 1 || height < 1 || channels < 1 || channels > 4 ||
      size != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * static_cast<std::size_t>(channels)) {
    throw Error("texture: inconsistent size " + std::to_string(width) + "x" + std::to_string(height) + "x" + std::to_string(channels));
  }
}

// Channels 1 to 4 expanded to RGBA: grey (v, v, v, 1), two channels (r, g, 0, 1), RGB alpha 1.
template <typename T>
std::array<T, 4> expand(const T* p, int channels, T zero, T one) {
  std::array<T, 4> c{p[0], p[0], p[0], one};
  if (channels >= 2) c[1] = p[1];
  if (channels >= 3) c[2] = p[2];
  if (channels == 2) c[2] = zero;
  if (channels == 4) c[3] = p[3];
  return c;
}

}  // namespace

Texture Texture::from_8bit(int width, int height, int channels, std::span<const std::uint8_t> bytes, bool srgb, Wrap wrap_s,
                           Wrap wrap_t) {
  check_size(width, height, channels, bytes.size());
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  const auto ch = static_cast<std::size_t>(channels);
  for (std::size_t i = 0; i < rgba.size() / 4; ++i) {
    const std::array<std::uint8_t, 4> c = expand<std::uint8_t>(bytes.data() + i * ch, channels, 0, 255);
    std::copy(c.begin(), c.end(), rgba.begin() + static_cast<std::ptrdiff_t>(4 * i));
  }
  return from_rgba8(width, height, std::move(rgba), srgb, wrap_s, wrap_t);
}

Texture Texture::from_rgba8(int width, int height, std::vector<std::uint8_t> rgba, bool srgb, Wrap wrap_s, Wrap wrap_t) {
  check_size(width, height, 4, rgba.size());
  return build(Level{width, height, std::move(rgba), {}}, srgb ? &codecs().srgb : &codecs().linear, wrap_s, wrap_t);
}

bool Texture::srgb() const { return data_ && data_->codec == &codecs().srgb; }

Texture Texture::from_float(int width, int height, int channels, std::span<const float> texels, Wrap wrap_s, Wrap wrap_t) {
  check_size(width, height, channels, texels.size());
  Level base{width, height, {}, std::vector<glm::vec4>(static_cast<std::size_t>(width) * static_cast<std::size_t>(height))};
  const auto ch = static_cast<std::size_t>(channels);
  auto clean = [](float v) { return std::isfinite(v) ? std::max(v, 0.0f) : 0.0f; };
  for (std::size_t i = 0; i < base.rgba32f.size(); ++i) {
    const std::array<float, 4> c = expand<float>(texels.data() + i * ch, channels, 0.0f, 1.0f);
    base.rgba32f[i] = glm::vec4(clean(c[0]), clean(c[1]), clean(c[2]), clean(c[3]));
  }
  return build(std::move(base), nullptr, wrap_s, wrap_t);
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

Texture Texture::build(Level base, const TextureCodec* codec, Wrap wrap_s, Wrap wrap_t) {
  auto pyramid = std::make_shared<Pyramid>();
  pyramid->codec = codec;
  pyramid->alpha = &codecs().linear;
  Texture t;
  t.wrap_s_ = wrap_s;
  t.wrap_t_ = wrap_t;
  t.data_ = pyramid;  // fetch() below decodes through it
  pyramid->levels.push_back(std::move(base));
  // Each level is filtered from the one above in linear float: level 1 from the stored level 0
  // (8-bit decoded on the fly), later ones from the previous level before it was rounded.
  std::vector<glm::vec4> prev;
  while (pyramid->levels.back().width > 1 || pyramid->levels.back().height > 1) {
    const Level& above = pyramid->levels.back();
    const int w = above.width;
    std::vector<glm::vec4> next = prev.empty() ? downsample(above.width, above.height, [&](int x, int y) { return t.fetch(above, x, y); })
                                               : downsample(above.width, above.height, [&](int x, int y) { return prev[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)]; });
    Level level{std::max(1, above.width / 2), std::max(1, above.height / 2), {}, {}};
    if (codec) {
      level.rgba8.resize(next.size() * 4);
      for_each_texel(next.size(), [&](std::size_t i) {
        for (int c = 0; c < 4; ++c) level.rgba8[4 * i + static_cast<std::size_t>(c)] = (c < 3 ? codec : pyramid->alpha)->nearest(next[i][c]);
      });
    } else {
      level.rgba32f = next;
    }
    pyramid->levels.push_back(std::move(level));
    prev = std::move(next);
  }
  return t;
}

std::size_t Texture::bytes() const {
  std::size_t n = 0;
  if (data_) {
    for (const Level& l : data_->levels) n += l.rgba8.size() + l.rgba32f.size() * sizeof(glm::vec4);
  }
  return n;
}

// Texel (x, y) of level l, in range; `build` also passes (i, 0) with i < width x height.
glm::vec4 Texture::fetch(const Level& l, int x, int y) const {
  const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(l.width) + static_cast<std::size_t>(x);
  if (l.rgba8.empty()) return l.rgba32f[i];
  const std::uint8_t* p = l.rgba8.data() + 4 * i;
  const std::array<float, 256>& d = data_->codec->decode;
  return glm::vec4(d[p[0]], d[p[1]], d[p[2]], data_->alpha->decode[p[3]]);
}

glm::vec4 Texture::bilinear(const Level& l, const glm::vec2& uv) const {
  const float x = uv.x * static_cast<float>(l.width) - 0.5f, y = uv.y * static_cast<float>(l.height) - 0.5f;
  const float fx = floor_exact(x), fy = floor_exact(y);
  const float ax = x - fx, ay = y - fy;
  const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
  const int xa = wrap(x0, l.width, wrap_s_), xb = wrap(x0 + 1, l.width, wrap_s_);
  const int ya = wrap(y0, l.height, wrap_t_), yb = wrap(y0 + 1, l.height, wrap_t_);
  return (1 - ay) * ((1 - ax) * fetch(l, xa, ya) + ax * fetch(l, xb, ya)) + ay * ((1 - ax) * fetch(l, xa, yb) + ax * fetch(l, xb, yb));
}

glm::vec4 Texture::sample(const glm::vec2& uv_in, float lod) const {
  if (!data_) return glm::vec4(1.0f);
  const std::vector<Level>& levels = data_->levels;
  glm::vec2 uv = uv_in;
  if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) uv = glm::vec2(0.0f);
  // Keep coordinates small so float texel arithmetic stays exact enough (repeat is periodic).
  if (wrap_s_ == Wrap::kRepeat) uv.x -= floor_exact(uv.x);
  if (wrap_t_ == Wrap::kRepeat) uv.y -= floor_exact(uv.y);
  const float max_lod = static_cast<float>(levels.size() - 1);
  lod = std::isfinite(lod) ? std::clamp(lod, 0.0f, max_lod) : 0.0f;
  const auto l0 = static_cast<std::size_t>(lod);
  const float f = lod - static_cast<float>(l0);
  const glm::vec4 a = bilinear(levels[l0], uv);
  if (f <= 0.0f || l0 + 1 >= levels.size()) return a;
  return (1.0f - f) * a + f * bilinear(levels[l0 + 1], uv);
}

}  // namespace renderer
