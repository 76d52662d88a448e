#include "app/sequence.h"

#include "app/commands.h"

#include <charconv>
#include <string>

namespace app {

std::vector<int> select_frames(int first, int last, int step, const Shard& shard) {
  std::vector<int> out;
  if (first > last || step < 1 || shard.count < 1 || shard.index < 0 || shard.index >= shard.count) return out;
  long long position = 0;
  for (long long f = first; f <= last; f += step, ++position) {
    if (position % shard.count == shard.index) out.push_back(static_cast<int>(f));
  }
  return out;
}

std::optional<int> parse_bounded(const std::string& text, int min, int max) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  long long v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || v < min || v > max) return std::nullopt;
  return static_cast<int>(v);
}

std::optional<Shard> parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) return std::nullopt;
  const std::optional<int> i = parse_bounded(text.substr(0, slash), 0, 99999), n = parse_bounded(text.substr(slash + 1), 1, 100000);
  if (!i || !n || *i >= *n) return std::nullopt;
  return Shard{.index = *i, .count = *n};
}

std::optional<std::pair<int, int>> parse_frame_range(const std::string& text) {
  auto number = [](const std::string& t) { return parse_bounded(t, 0, 9999999); };  // frames 0 .. 9,999,999
  const auto dash = text.find('-');
  const std::optional<int> a = number(text.substr(0, dash));
  const std::optional<int> b = dash == std::string::npos ? a : number(text.substr(dash + 1));
  if (!a || !b || *b < *a) return std::nullopt;
  return std::make_pair(*a, *b);
}

std::optional<std::pair<int, int>> parse_resolution(const std::string& text) {
  const std::size_t x = text.find_first_of("xX");
  if (x == std::string::npos) return std::nullopt;
  const std::optional<int> w = parse_bounded(text.substr(0, x), 1, 16384), h = parse_bounded(text.substr(x + 1), 1, 16384);
  if (!w || !h) return std::nullopt;
  return std::make_pair(*w, *h);
}

}  // namespace app
