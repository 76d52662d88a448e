#include "app/device_config.h"

#include "scenes/error.h"

#include <algorithm>
#include <array>
#include <fstream>
#include <string_view>

namespace app {
namespace {

// Embree's ISA names, each level including the ones before it.
constexpr std::array<std::string_view, 5> kIsas = {"sse2", "sse4.2", "avx", "avx2", "avx512"};

int isa_level(std::string_view name) {
  const auto it = std::find(kIsas.begin(), kIsas.end(), name);
  return it == kIsas.end() ? -1 : static_cast<int>(it - kIsas.begin());
}

int cpu_level() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512cd") &&
      __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl")) {
    return 4;
  }
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2")) return 3;
  if (__builtin_cpu_supports("avx")) return 2;
  if (__builtin_cpu_supports("sse4.2")) return 1;
  return 0;
}

// The value of the last "key=value" token of a comma-separated configuration ("" if none).
std::string last_value(const std::string& config, std::string_view key) {
  std::string value;
  std::size_t start = 0;
  while (start <= config.size()) {
    const std::size_t end = std::min(config.find(',', start), config.size());
    const std::string_view token(config.data() + start, end - start);
    if (token.size() > key.size() && token.substr(0, key.size()) == key && token[key.size()] == '=') {
      value = std::string(token.substr(key.size() + 1));
    }
    start = end + 1;
  }
  return value;
}

// Embree 3's documented rtcNewDevice keys (it ignores any other without a word).
constexpr std::array<std::string_view, 10> kKeys = {"threads", "user_threads", "set_affinity", "start_threads", "isa",
                                                    "max_isa", "hugepages", "enable_selockmemoryprivilege", "verbose", "frequency_level"};

// Throws scenes::InputError for a token that is not key=value with a documented key, or an ISA
// value that is not one of Embree's names.
void check_tokens(const std::string& config) {
  std::size_t start = 0;
  while (start < config.size()) {
    const std::size_t end = std::min(config.find(',', start), config.size());
    const std::string token = config.substr(start, end - start);
    const std::size_t eq = token.find('=');
    const std::string key = token.substr(0, eq);
    if (eq == std::string::npos || std::find(kKeys.begin(), kKeys.end(), key) == kKeys.end()) {
      throw scenes::InputError("--embree-config", "", "\"" + token + "\" is not one of Embree's key=value settings (threads, isa, max_isa, verbose, ...)");
    }
    if ((key == "isa" || key == "max_isa") && isa_level(token.substr(eq + 1)) < 0) {
      throw scenes::InputError("--embree-config", "", key + ": expected sse2, sse4.2, avx, avx2 or avx512, got \"" + token.substr(eq + 1) + "\"");
    }
    start = end + 1;
  }
}

}  // namespace

std::string embree_device_config(int threads, const DeviceOptions& o) {
  const std::string& extra = o.embree_config;
  const bool allowed = std::all_of(extra.begin(), extra.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '=' || c == '.' || c == ',';
  });
  if (!allowed) throw scenes::InputError("--embree-config", "", "expected comma-separated key=value tokens of [A-Za-z0-9_.], got \"" + extra + "\"");
  check_tokens(extra);
  if (o.portable && !last_value(extra, "isa").empty()) {
    throw scenes::InputError("--embree-config", "", "isa=" + last_value(extra, "isa") + " conflicts with --portable, which pins isa=" +
                                                        kPortableIsa + " (use max_isa= to simulate an older CPU)");
  }
  std::string config = threads > 0 ? "threads=" + std::to_string(threads) : "";
  auto add = [&](const std::string& token) {
    if (token.empty()) return;
    if (!config.empty()) config += ',';
    config += token;
  };
  if (o.portable) add(std::string("isa=") + kPortableIsa);
  add(extra);
  return config;
}

std::string embree_isa(const DeviceOptions& o) {
  int level = o.portable ? isa_level(kPortableIsa) : cpu_level();
  if (const int forced = isa_level(last_value(o.embree_config, "isa")); forced >= 0 && !o.portable) level = forced;
  if (const int cap = isa_level(last_value(o.embree_config, "max_isa")); cap >= 0) level = std::min(level, cap);
  return std::string(kIsas[static_cast<std::size_t>(std::max(level, 0))]);
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) != 0) continue;
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) break;
    const std::size_t start = line.find_first_not_of(' ', colon + 1);
    return start == std::string::npos ? "unknown" : line.substr(start);
  }
  return "unknown";
}

}  // namespace app
