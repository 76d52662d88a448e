#include "app/frame_summary.h"
#include "app/manifest.h"

#include <Imath/half.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>

namespace app {
namespace {

// A W x H frame with R = x, G = y, B = 0.5 (FLOAT) and A = 1 (HALF), Z = x + y (FLOAT).
renderer::FramePixels ramp(int w, int h) {
  renderer::FramePixels p;
  p.width = w, p.height = h;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  auto channel = [&](const char* name, renderer::ChannelType type, auto value) {
    renderer::FrameChannel c{name, type, std::vector<std::uint32_t>(n)};
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const float v = value(x, y);
        c.bits[static_cast<std::size_t>(y * w + x)] = type == renderer::ChannelType::kHalf ? half(v).bits() : std::bit_cast<std::uint32_t>(v);
      }
    p.channels.push_back(std::move(c));
  };
  channel("A", renderer::ChannelType::kHalf, [](int, int) { return 1.0f; });
  channel("B", renderer::ChannelType::kFloat, [](int, int) { return 0.5f; });
  channel("G", renderer::ChannelType::kFloat, [](int, int y) { return static_cast<float>(y); });
  channel("R", renderer::ChannelType::kFloat, [](int x, int) { return static_cast<float>(x); });
  channel("Z", renderer::ChannelType::kFloat, [](int x, int y) { return static_cast<float>(x + y); });
  return p;
}

TEST(FrameSummary, MeansAndThumbnailCellsAreExactAreaAverages) {
  const FrameSummary s = summarize(ramp(32, 18));  // cells 8 x 5 (18 * 8 / 32 = 4.5 rounds to 5)
  EXPECT_EQ(s.thumb_width, 8);
  EXPECT_EQ(s.thumb_height, 5);
  EXPECT_EQ(s.thumb_channels, (std::vector<std::string>{"R", "G", "B", "A"}));
  EXPECT_DOUBLE_EQ(s.mean.at("R"), 15.5);
  EXPECT_DOUBLE_EQ(s.mean.at("G"), 8.5);
  EXPECT_DOUBLE_EQ(s.mean.at("Z"), 24.0);
  EXPECT_DOUBLE_EQ(s.mean.at("A"), 1.0);
  ASSERT_EQ(s.thumb.size(), 8u * 5u * 4u);
  // Cell (2, 1): the columns x with x * 8 / 32 = 2 (8..11) and rows y with y * 5 / 18 = 1 (4..7).
  const std::size_t cell = (1 * 8 + 2) * 4;
  EXPECT_DOUBLE_EQ(s.thumb[cell + 0], 9.5);
  EXPECT_DOUBLE_EQ(s.thumb[cell + 1], 5.5);
  EXPECT_DOUBLE_EQ(s.thumb[cell + 2], 0.5);
  EXPECT_DOUBLE_EQ(s.thumb[cell + 3], 1.0);
}

TEST(FrameSummary, DifferencesOfSummaries) {
  const FrameSummary a = summarize(ramp(32, 18));
  SummaryDifference d = compare_summaries(a, a);
  EXPECT_TRUE(d.comparable);
  EXPECT_EQ(d.max_abs, 0.0);
  EXPECT_TRUE(std::isinf(d.psnr_db));
  FrameSummary b = a;
  b.thumb[7] += 0.125;
  d = compare_summaries(a, b);
  EXPECT_DOUBLE_EQ(d.max_abs, 0.125);
  EXPECT_NEAR(d.psnr_db, 10.0 * std::log10(160.0 / (0.125 * 0.125)), 1e-9);
  EXPECT_FALSE(compare_summaries(a, summarize(ramp(16, 9))).comparable);
}

}  // namespace
}  // namespace app
