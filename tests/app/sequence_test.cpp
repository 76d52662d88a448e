// Unit tests of app/sequence.h: frame selection and shards, and the option parsers.
#include "app/sequence.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace app {
namespace {

TEST(Sequence, RangeStepAndShards) {
  EXPECT_EQ(select_frames(0, 9, 1, {}), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(select_frames(3, 12, 4, {}), (std::vector<int>{3, 7, 11}));
  EXPECT_EQ(select_frames(0, 9, 1, {.index = 1, .count = 3}), (std::vector<int>{1, 4, 7}));
  EXPECT_EQ(select_frames(0, 20, 2, {.index = 2, .count = 4}), (std::vector<int>{4, 12, 20}));
  EXPECT_TRUE(select_frames(0, 1, 1, {.index = 2, .count = 3}).empty());
  // Property: for any range, step and shard count the shards partition the range, and their
  // sizes differ by at most one.
  for (int first = 0; first < 4; ++first)
    for (int last = first; last < first + 30; last += 7)
      for (int step = 1; step <= 5; ++step)
        for (int n = 1; n <= 6; ++n) {
          const std::vector<int> all = select_frames(first, last, step, {});
          std::vector<int> joined;
          std::size_t lo = all.size(), hi = 0;
          for (int i = 0; i < n; ++i) {
            const std::vector<int> part = select_frames(first, last, step, {.index = i, .count = n});
            lo = std::min(lo, part.size());
            hi = std::max(hi, part.size());
            joined.insert(joined.end(), part.begin(), part.end());
          }
          std::sort(joined.begin(), joined.end());
          EXPECT_EQ(joined, all);
          EXPECT_LE(hi - lo, 1u);
        }
}

TEST(Sequence, ParseShard) {
  ASSERT_TRUE(parse_shard("0/1"));
  EXPECT_EQ(parse_shard("3/8")->index, 3);
  EXPECT_EQ(parse_shard("3/8")->count, 8);
  for (const char* bad : {"", "8/8", "-1/4", "1/0", "1", "1/2/3", "a/b", "1/ 2", "1/2x"}) EXPECT_FALSE(parse_shard(bad)) << bad;
}

TEST(CliParsers, NumbersNeverWrapAround) {
  EXPECT_EQ(parse_bounded("4294967296", 0, 100000), std::nullopt);
  EXPECT_EQ(parse_bounded("99999999999999999999999", 0, 100000), std::nullopt);
  EXPECT_EQ(parse_bounded("-1", 0, 10), std::nullopt);
  EXPECT_EQ(parse_bounded("", 0, 10), std::nullopt);
  EXPECT_EQ(parse_bounded("10", 0, 10), 10);
  EXPECT_EQ(parse_shard("4294967296/5"), std::nullopt);
  EXPECT_EQ(parse_shard("1/4294967297"), std::nullopt);
  ASSERT_TRUE(parse_shard("3/4"));
  EXPECT_EQ(parse_shard("3/4")->index, 3);
  EXPECT_EQ(parse_resolution("4294967360x36"), std::nullopt);
  EXPECT_EQ(parse_resolution("64x36x"), std::nullopt);
  EXPECT_EQ(parse_resolution("64X36"), std::make_optional(std::make_pair(64, 36)));
}

TEST(CliParsers, FrameRanges) {
  EXPECT_EQ(parse_frame_range("3-7"), std::make_optional(std::make_pair(3, 7)));
  EXPECT_EQ(parse_frame_range("12"), std::make_optional(std::make_pair(12, 12)));
  EXPECT_EQ(parse_frame_range("0-9999999"), std::make_optional(std::make_pair(0, 9999999)));
  for (const char* bad : {"", "-", "7-3", "-3", "3-", "a-b", "1-2-3", "10000000", "0-10000000", " 1-2", "1.5"}) {
    EXPECT_EQ(parse_frame_range(bad), std::nullopt) << bad;
  }
}

TEST(CliParsers, Resolutions) {
  EXPECT_EQ(parse_resolution("1x1"), std::make_optional(std::make_pair(1, 1)));
  EXPECT_EQ(parse_resolution("16384x16384"), std::make_optional(std::make_pair(16384, 16384)));
  for (const char* bad : {"", "x", "640", "640x", "x360", "0x360", "640x0", "16385x1", "640*360", "-640x360"}) {
    EXPECT_EQ(parse_resolution(bad), std::nullopt) << bad;
  }
}

}  // namespace
}  // namespace app
