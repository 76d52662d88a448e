#include "renderer/texture.h"

#include "renderer/error.h"

#include <glm/vec4.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace renderer {
namespace {

// A 4 x 2 texture: left half black, right half white (linear 8-bit values).
Texture halves(Wrap s, Wrap t) {
  std::vector<std::uint8_t> px;
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) px.insert(px.end(), 4, x < 2 ? std::uint8_t{0} : std::uint8_t{255});
  return Texture::from_8bit(4, 2, 4, px, false, s, t);
}

TEST(Texture, BilinearAtTexelCentresAndBetween) {
  const Texture t = halves(Wrap::kClamp, Wrap::kClamp);
  EXPECT_EQ(t.level_count(), 3);  // 4x2, 2x1, 1x1
  EXPECT_FLOAT_EQ(t.sample({0.125f, 0.25f}, 0.0f).r, 0.0f);  // centre of texel 0
  EXPECT_FLOAT_EQ(t.sample({0.875f, 0.25f}, 0.0f).r, 1.0f);  // centre of texel 3
  EXPECT_FLOAT_EQ(t.sample({0.5f, 0.25f}, 0.0f).r, 0.5f);    // between texels 1 and 2
  // The coarsest level is the average (stored as the nearest 8-bit code, 127 / 255); lod in
  // between blends the levels.
  EXPECT_NEAR(t.sample({0.1f, 0.5f}, 2.0f).r, 0.5f, 0.5f / 255.0f);
  EXPECT_NEAR(t.sample({0.125f, 0.25f}, 1.5f).r, 0.5f * t.sample({0.125f, 0.25f}, 1.0f).r + 0.5f * t.sample({0.125f, 0.25f}, 2.0f).r, 1e-6f);
}

TEST(Texture, WrapModesFollowGltfSamplers) {
  const Texture rep = halves(Wrap::kRepeat, Wrap::kRepeat), clamp = halves(Wrap::kClamp, Wrap::kClamp),
                mirror = halves(Wrap::kMirror, Wrap::kMirror);
  EXPECT_FLOAT_EQ(rep.sample({1.125f, 0.25f}, 0.0f).r, 0.0f);     // wraps to texel 0
  EXPECT_FLOAT_EQ(clamp.sample({1.125f, 0.25f}, 0.0f).r, 1.0f);   // clamps to the last texel
  EXPECT_FLOAT_EQ(mirror.sample({1.125f, 0.25f}, 0.0f).r, 1.0f);  // mirrors back onto texel 3
  EXPECT_FLOAT_EQ(mirror.sample({-0.125f, 0.25f}, 0.0f).r, 0.0f);
}

TEST(Texture, SrgbIsDecodedToLinear) {
  const std::vector<std::uint8_t> px = {188, 188, 188, 255};
  const Texture t = Texture::from_8bit(1, 1, 4, px, true, Wrap::kRepeat, Wrap::kRepeat);
  EXPECT_NEAR(t.sample({0.5f, 0.5f}, 0.0f).r, 0.5029f, 1e-3f);  // sRGB 188 is linear ~0.503
  EXPECT_EQ(t.sample({0.5f, 0.5f}, 0.0f).a, 1.0f);
}

// A w x h test image of 4 channels with values in [0, 1] (no two neighbours alike).
std::vector<float> ramp(int w, int h) {
  std::vector<float> v(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>((i * 2654435761u) % 1000u) / 999.0f;
  return v;
}

TEST(Texture, MipLevelsAreAreaAveragesThatKeepTheMean) {
  // Odd sizes too: 37 x 23 -> 18 x 11 -> 9 x 5 -> 4 x 2 -> 2 x 1 -> 1 x 1, each texel the
  // exact area average of the texels under it, so every level keeps the image's mean.
  const std::vector<float> v = ramp(37, 23);
  const Texture t = Texture::from_float(37, 23, 4, v, Wrap::kClamp, Wrap::kClamp);
  ASSERT_EQ(t.level_count(), 6);
  glm::dvec4 mean(0.0);
  for (std::size_t i = 0; i < v.size(); ++i) mean[static_cast<int>(i % 4)] += v[i] / (37.0 * 23.0);
  const glm::vec4 top = t.sample({0.5f, 0.5f}, 5.0f);
  for (int c = 0; c < 4; ++c) EXPECT_NEAR(top[c], mean[c], 1e-5) << c;
  // 3 x 1 down to 1 x 1: the plain mean of the three.
  const std::vector<float> three = {0.0f, 0.3f, 0.9f};
  EXPECT_NEAR(Texture::from_float(3, 1, 1, three, Wrap::kClamp, Wrap::kClamp).sample({0.5f, 0.5f}, 1.0f).r, 0.4f, 1e-6f);
}

TEST(Texture, EightBitTexturesStayEightBitWithinHalfACodeOfFloat) {
  // The same bytes as an 8-bit texture and as float texels: level 0 identical, every MIP level
  // within half an 8-bit step (linear) of the float pyramid, at a quarter of the memory or less.
  std::vector<std::uint8_t> bytes(64 * 32 * 4);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>((i * 40503u) >> 3);
  const Texture b = Texture::from_8bit(64, 32, 4, bytes, false, Wrap::kRepeat, Wrap::kRepeat);
  std::vector<float> f(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) f[i] = bytes[i] / 255.0f;
  const Texture ft = Texture::from_float(64, 32, 4, f, Wrap::kRepeat, Wrap::kRepeat);
  ASSERT_EQ(b.level_count(), ft.level_count());
  EXPECT_EQ(b.rgba8().size(), bytes.size());
  EXPECT_TRUE(ft.rgba8().empty());
  EXPECT_LE(b.bytes() * 4, ft.bytes());
  for (int level = 0; level < b.level_count(); ++level) {
    for (float u = 0.01f; u < 1.0f; u += 0.049f) {
      const glm::vec4 d = b.sample({u, 1.0f - u}, static_cast<float>(level)) - ft.sample({u, 1.0f - u}, static_cast<float>(level));
      for (int c = 0; c < 4; ++c) EXPECT_LE(std::abs(d[c]), level == 0 ? 0.0f : 0.5f / 255.0f + 1e-6f) << level << " " << u;
    }
  }
}

TEST(Texture, CopiesShareTheirTexels) {
  const std::vector<std::uint8_t> px(16 * 16 * 4, 200);
  const Texture a = Texture::from_rgba8(16, 16, px, true, Wrap::kRepeat, Wrap::kRepeat);
  const Texture b = a;  // NOLINT(performance-unnecessary-copy-initialization): the point of the test
  EXPECT_EQ(a.rgba8().data(), b.rgba8().data());
  EXPECT_TRUE(a.srgb());
  EXPECT_FALSE(Texture::from_rgba8(16, 16, px, false, Wrap::kRepeat, Wrap::kRepeat).srgb());
  EXPECT_THROW(Texture::from_rgba8(16, 15, px, true, Wrap::kRepeat, Wrap::kRepeat), renderer::Error);
}

}  // namespace
}  // namespace renderer
