// app/sequence.h: which frames a render process renders (--frames, --step, --shard), and the
// parsers of the command line's frame, shard and resolution options.
//
//   std::vector<int> mine = app::select_frames(0, 99, 2, {.index = 1, .count = 4});
//   // frames 0, 2, 4, ... 98 are the range; shard 1 of 4 gets its entries 1, 5, 9, ...: 2, 10, 18, ...
//
// The range is first, first + step, ... (<= last). Shard I of N (0 <= I < N) renders the
// entries whose position i in that list has i mod N == I, so N processes given the same range
// and step and the shards 0 .. N-1 render every frame exactly once between them, and each
// process's share differs by at most one frame from another's.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace app {

struct Shard {
  int index = 0;  // 0-based
  int count = 1;  // >= 1
};

// Frames of [first, last] with the step, in increasing order, restricted to the shard.
// Requires first <= last, step >= 1, 0 <= shard.index < shard.count.
std::vector<int> select_frames(int first, int last, int step, const Shard& shard);

// Parses "I/N" with 0 <= I < N <= 100000; nullopt when malformed or out of range.
std::optional<Shard> parse_shard(const std::string& text);

// Parses "A-B" or "A" (0 <= A <= B <= 9999999); nullopt when malformed.
std::optional<std::pair<int, int>> parse_frame_range(const std::string& text);

// Parses "WxH" or "WXH" (each 1..16384); nullopt when malformed.
std::optional<std::pair<int, int>> parse_resolution(const std::string& text);

// Decimal digits only, as an int in [min, max] (min >= 0); nullopt otherwise, also for numbers
// too long for any integer type (no wrap-around).
std::optional<int> parse_bounded(const std::string& text, int min, int max);

}  // namespace app
