#include "app/device_config.h"

#include "scenes/error.h"

#include <gtest/gtest.h>

namespace app {
namespace {

TEST(DeviceConfig, PortableModePinsSse2AndKeepsWhatTheUserAppends) {
  EXPECT_EQ(embree_device_config(0, {}), "");
  EXPECT_EQ(embree_device_config(3, {}), "threads=3");
  EXPECT_EQ(embree_device_config(0, {.portable = true, .embree_config = ""}), "isa=sse2");
  EXPECT_EQ(embree_device_config(2, {.portable = true, .embree_config = "max_isa=avx2,verbose=0"}), "threads=2,isa=sse2,max_isa=avx2,verbose=0");
  EXPECT_EQ(embree_device_config(0, {.portable = false, .embree_config = "isa=avx"}), "isa=avx");
  EXPECT_THROW(embree_device_config(0, {.portable = true, .embree_config = "isa=avx"}), scenes::InputError);
  EXPECT_THROW(embree_device_config(0, {.portable = false, .embree_config = "max_isa"}), scenes::InputError);
  EXPECT_THROW(embree_device_config(0, {.portable = false, .embree_config = "isa=sse3"}), scenes::InputError);
  EXPECT_THROW(embree_device_config(0, {.portable = false, .embree_config = "threads=1 verbose=1"}), scenes::InputError);
}

TEST(DeviceConfig, TheIsaFollowsEmbreesRules) {
  EXPECT_EQ(embree_isa({.portable = true, .embree_config = ""}), "sse2");
  EXPECT_EQ(embree_isa({.portable = true, .embree_config = "max_isa=avx512"}), "sse2");
  EXPECT_EQ(embree_isa({.portable = false, .embree_config = "max_isa=sse2"}), "sse2");
  EXPECT_EQ(embree_isa({.portable = false, .embree_config = "isa=sse4.2"}), "sse4.2");
  EXPECT_EQ(embree_isa({.portable = false, .embree_config = "isa=avx2,max_isa=avx"}), "avx");
  // Native: the CPU's best, at least SSE2 on x86-64, and never above what max_isa allows.
  const std::string best = embree_isa({});
  EXPECT_TRUE(best == "sse2" || best == "sse4.2" || best == "avx" || best == "avx2" || best == "avx512") << best;
  EXPECT_EQ(embree_isa({.portable = false, .embree_config = "max_isa=" + best}), best);
  EXPECT_FALSE(cpu_model().empty());
}

}  // namespace
}  // namespace app
