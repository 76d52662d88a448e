#include "app/sequence.h"

#include <cstdio>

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

std::optional<Shard> parse_shard(const std::string& text) {
  if (text.empty() || text.find_first_not_of("0123456789/") != std::string::npos) return std::nullopt;
  int i = 0, n = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &i, &slash, &n, &extra) != 3 || slash != '/') return std::nullopt;
  if (n < 1 || n > 100000 || i < 0 || i >= n) return std::nullopt;
  return Shard{.index = i, .count = n};
}

}  // namespace app
