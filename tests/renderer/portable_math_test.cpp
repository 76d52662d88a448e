#include "renderer/portable_math.h"
#include "portable/math.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <regex>
#include <string>
#include <vector>

namespace renderer {
namespace {

TEST(PortableMath, NextFloatUpAndDownAreNextafterBitForBit) {
  constexpr float inf = std::numeric_limits<float>::infinity();
  std::vector<float> xs = {0.0f, -0.0f, std::numeric_limits<float>::denorm_min(), -std::numeric_limits<float>::denorm_min(),
                           std::numeric_limits<float>::min(), -std::numeric_limits<float>::min(), std::numeric_limits<float>::max(),
                           -std::numeric_limits<float>::max(), inf, -inf, 1.0f, -1.0f, std::nanf("")};
  for (std::uint32_t i = 0; i < 100000; ++i) xs.push_back(std::bit_cast<float>(i * 2654435761u));  // every exponent, both signs
  auto same = [](float a, float b) { return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b) || (std::isnan(a) && std::isnan(b)); };
  for (float x : xs) {
    ASSERT_TRUE(same(next_float_up(x), std::nextafter(x, inf))) << x;
    ASSERT_TRUE(same(next_float_down(x), std::nextafter(x, -inf))) << x;
  }
}

TEST(PortableMath, FloatStepsAlongASignAreNextafterBitForBit) {
  constexpr float inf = std::numeric_limits<float>::infinity();
  std::vector<float> xs = {0.0f, -0.0f, std::numeric_limits<float>::denorm_min(), -std::numeric_limits<float>::denorm_min(),
                           std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(), inf, -inf, 1.0f, -1.0f, std::nanf("")};
  for (std::uint32_t i = 0; i < 60000; ++i) xs.push_back(std::bit_cast<float>(i * 2654435761u));  // every exponent, both signs
  const std::vector<float> ns = {1.0f, -1.0f, 0.0f, -0.0f, std::nanf(""), 1e-30f, -1e-30f, inf, -inf};
  auto same = [](float a, float b) { return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b) || (std::isnan(a) && std::isnan(b)); };
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const float x[3] = {xs[i], xs[(i * 7 + 1) % xs.size()], xs[(i * 13 + 2) % xs.size()]};
    const float n[3] = {ns[i % ns.size()], ns[(i / ns.size()) % ns.size()], ns[(i / 81) % ns.size()]};
    float out[3];
    next_float_along3(x, n, out);
    for (int k = 0; k < 3; ++k) {
      const float want = n[k] > 0.0f ? std::nextafter(x[k], inf) : n[k] < 0.0f ? std::nextafter(x[k], -inf) : x[k];
      ASSERT_TRUE(same(out[k], want)) << x[k] << " along " << n[k];
    }
  }
}

TEST(PortableMath, FloorExactIsStdFloorBitForBit) {
  constexpr float inf = std::numeric_limits<float>::infinity();
  std::vector<float> xs = {0.0f, -0.0f, 0.5f, -0.5f, 1.0f, -1.0f, std::nextafter(1.0f, 0.0f), std::nextafter(-1.0f, 0.0f),
                           std::numeric_limits<float>::denorm_min(), -std::numeric_limits<float>::denorm_min(), 8388607.5f,
                           -8388607.5f, 8388608.0f, -8388608.0f, 8388609.0f, 2147483648.0f, -2147483648.0f, 3e9f, -3e9f,
                           std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(), inf, -inf, std::nanf("")};
  for (int i = 0; i < 200000; ++i) xs.push_back(static_cast<float>(i - 100000) / 64.0f + 1.0f / 3.0f);
  for (std::uint32_t i = 0; i < 100000; ++i) xs.push_back(std::bit_cast<float>(i * 2654435761u));  // every exponent, both signs
  auto same = [](float a, float b) { return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b) || (std::isnan(a) && std::isnan(b)); };
  for (float x : xs) ASSERT_TRUE(same(floor_exact(x), std::floor(x))) << x;
}

TEST(PortableMath, FourLaneSinCosIsTheScalarOneBitForBit) {
  // Sample values (every octant edge of [0, 1), just below 1), negatives, -0, large values
  // (some beyond 2^23 and 2^31, where floor must keep them) and random bit patterns.
  std::vector<float> us = {0.0f, -0.0f, 0.125f, 0.25f, 0.375f, 0.5f, 0.625f, 0.75f, 0.875f, std::nextafter(1.0f, 0.0f),
                           -0.3f, -1.0f, -2.5f, 1e7f, 8388609.0f, -8388609.5f, 3e9f, -3e9f, 1e30f};
  for (int i = 0; i < 200000; ++i) us.push_back(static_cast<float>(i % 40000) / 40000.0f + static_cast<float>(i / 40000) - 2.0f);
  for (std::uint32_t i = 0; i < 100000; ++i) {
    const float x = std::bit_cast<float>(i * 2654435761u);
    if (std::isfinite(x)) us.push_back(x);
  }
  while (us.size() % 4 != 0) us.push_back(0.5f);
  auto bits = [](float v) { return std::bit_cast<std::uint32_t>(v); };
  for (std::size_t i = 0; i < us.size(); i += 4) {
    float s4[4], c4[4];
    sincos_turns4(&us[i], s4, c4);
    for (std::size_t k = 0; k < 4; ++k) {
      float s = 0.0f, c = 0.0f;
      sincos_turns(us[i + k], s, c);
      ASSERT_EQ(bits(s4[k]), bits(s)) << us[i + k];
      ASSERT_EQ(bits(c4[k]), bits(c)) << us[i + k];
    }
  }
}

TEST(PortableMath, SinCosOfTurnsMatchesDoublePrecisionEverywhere) {
  // Every octant and its edges, a dense grid, negative and large arguments: within 3e-7 of
  // double-precision sin and cos, and on the unit circle.
  double worst = 0.0;
  for (int i = -40000; i <= 40000; ++i) {
    const float u = static_cast<float>(i) / 16384.0f + (i % 7) * 1e-5f;
    float s = 0.0f, c = 0.0f;
    sincos_turns(u, s, c);
    const double a = 2.0 * std::numbers::pi * static_cast<double>(u);
    worst = std::max({worst, std::abs(s - std::sin(a)), std::abs(c - std::cos(a))});
    ASSERT_NEAR(static_cast<double>(s) * s + static_cast<double>(c) * c, 1.0, 1e-6) << u;
  }
  EXPECT_LT(worst, 3e-7);
  // Exact where the turn says so.
  float s = 1.0f, c = 1.0f;
  sincos_turns(0.25f, s, c);
  EXPECT_EQ(s, 1.0f);
  EXPECT_EQ(c, 0.0f);
  sincos_turns(0.5f, s, c);
  EXPECT_EQ(s, 0.0f);
  EXPECT_EQ(c, -1.0f);
  sincos_turns(0.0f, s, c);
  EXPECT_EQ(s, 0.0f);
  EXPECT_EQ(c, 1.0f);
  sincos_turns(0.99999994f, s, c);  // just below a full turn
  EXPECT_NEAR(s, 0.0f, 1e-6f);
  EXPECT_NEAR(c, 1.0f, 1e-6f);
}

}  // namespace
}  // namespace renderer

// portable/math.h: SLEEF's deterministic functions, within their 1 ulp of the double result
// (float) and close to <cmath>'s (double) over the ranges the renderer and animation use.
TEST(PortableMath, ElementaryFunctionsAreAccurate) {
  for (int i = -2000; i <= 2000; ++i) {
    const double x = i * 0.00314159;
    EXPECT_NEAR(portable::sin(x), std::sin(x), 2e-16 * 4);
    EXPECT_NEAR(portable::cos(x), std::cos(x), 2e-16 * 4);
    EXPECT_NEAR(portable::atan2(x, 0.7), std::atan2(x, 0.7), 1e-15);
    const double u = i / 2000.0;  // [-1, 1]
    EXPECT_NEAR(portable::acos(u), std::acos(u), 1e-15);
    EXPECT_NEAR(portable::asin(u), std::asin(u), 1e-15);
    const double p = 1e-3 + (i + 2000) * 0.01;
    EXPECT_NEAR(portable::pow(p, 2.4) / std::pow(p, 2.4), 1.0, 1e-15);
    EXPECT_NEAR(portable::log2(p) - std::log2(p), 0.0, 1e-14);
    const float f = static_cast<float>(x), fp = static_cast<float>(p);
    EXPECT_NEAR(portable::cos(f), std::cos(static_cast<double>(f)), 1.2e-7);
    EXPECT_NEAR(portable::pow(fp, 0.5f) / std::pow(static_cast<double>(fp), 0.5), 1.0, 1.2e-7);
    EXPECT_NEAR(portable::log2(fp), std::log2(static_cast<double>(fp)), 3e-7 * std::max(1.0, std::abs(std::log2(static_cast<double>(fp)))));
    EXPECT_NEAR(portable::exp(-fp * 0.01f), std::exp(-static_cast<double>(fp) * 0.01), 1.2e-7);
  }
}

// Everything that decides pixels (animation/, renderer/, scenes/, app/) calls portable/math.h
// for the functions glibc dispatches by CPU, never <cmath>'s or glm's wrappers of them.
TEST(PortableMath, PixelPathSourcesCallNoCpuDispatchedLibmFunction) {
  const std::regex dispatched(
      R"((std::|glm::|\b)(sin|cos|tan|asin|acos|atan|atan2|exp|log|log2|pow|exp2|expm1|sincos|sinf|cosf|tanf|expf|logf|log2f|powf|exp2f|sincosf|atan2f|acosf|asinf|atanf)\s*\()"
      "|glm::(slerp|rotate|angleAxis|eulerAngles|angle|axis|perspective|pitch|yaw|roll)\\s*\\(");
  std::vector<std::string> found;
  for (const char* module : {"animation", "renderer", "scenes", "app"}) {
    for (const auto& e : std::filesystem::recursive_directory_iterator(std::filesystem::path(FLYTHROUGH_SOURCE_DIR) / module)) {
      const std::string ext = e.path().extension().string();
      if (ext != ".cpp" && ext != ".h") continue;
      std::ifstream in(e.path());
      std::string line;
      for (int n = 1; std::getline(in, line); ++n) {
        const std::string code = line.substr(0, line.find("//"));  // comments may name them
        std::smatch m;
        if (std::regex_search(code, m, dispatched)) {
          // Members and other names that merely end like one (s.pow(, my_sin() are not calls of libm.
          const std::size_t at = static_cast<std::size_t>(m.position(0));
          const char before = at > 0 ? code[at - 1] : ' ';
          if (m[1].str().empty() && (std::isalnum(static_cast<unsigned char>(before)) || before == '_' || before == '.' || before == ':' || before == '>')) continue;
          // "FrameLog log(...)" declares a variable: the word before is a type, not `return`.
          const std::string head = code.substr(0, at);
          const std::size_t end = head.find_last_not_of(' ');
          const bool after_word = end != std::string::npos && (std::isalnum(static_cast<unsigned char>(head[end])) || head[end] == '_' || head[end] == '>');
          if (m[1].str().empty() && after_word && !head.ends_with("return ")) continue;
          found.push_back(e.path().lexically_relative(FLYTHROUGH_SOURCE_DIR).string() + ":" + std::to_string(n) + ": " + line);
        }
      }
    }
  }
  EXPECT_TRUE(found.empty()) << "CPU-dispatched libm calls in the pixel path (use portable/math.h):\n" << [&] {
    std::string s;
    for (const std::string& f : found) s += f + "\n";
    return s;
  }();
}
