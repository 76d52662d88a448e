#include "renderer/texture.h"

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
  // The coarsest level is the average; lod in between blends the levels.
  EXPECT_NEAR(t.sample({0.1f, 0.5f}, 2.0f).r, 0.5f, 1e-6f);
  EXPECT_NEAR(t.sample({0.125f, 0.25f}, 1.5f).r, 0.5f * t.sample({0.125f, 0.25f}, 1.0f).r + 0.25f, 1e-6f);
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

}  // namespace
}  // namespace renderer
