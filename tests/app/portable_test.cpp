// Portable checksums (app/device_config.h): every CPU level this machine can simulate gives the
// same frames in portable mode, also with glibc's maths narrowed to older CPUs' variants.
#include "app/device_config.h"
#include "tests/app/cli_support.h"

#include <gtest/gtest.h>

#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

using cli_support::CliTest;
using cli_support::shell_quote;

class Portable : public CliTest {
 protected:
  Portable() : CliTest("flythrough_portable_test") {}

  // The Embree ISAs this CPU supports, oldest first (what max_isa= can simulate here).
  static std::vector<std::string> isas() {
    std::vector<std::string> out;
    for (const char* isa : {"sse2", "sse4.2", "avx", "avx2", "avx512"}) {
      if (app::embree_isa({.portable = false, .embree_config = std::string("max_isa=") + isa}) == isa) out.push_back(isa);
    }
    return out;
  }

  // Renders `args` into a fresh directory with `env` before the command; the frames' checksums.
  std::string checksums(const std::string& args, const std::string& env = "") {
    const std::string out = "out" + std::to_string(++runs_);
    const auto r = sh(env + " \"$F\" render " + args + " --out " + out + " -q >/dev/null && \"$F\" checksum " + out);
    EXPECT_EQ(r.code, 0) << args << "\n" << r.err;
    std::istringstream in(r.out);
    std::string file, sum, all;
    while (in >> file >> sum) all += sum.substr(0, 16) + " ";
    return all;
  }

  int runs_ = 0;
};

// The glibc 2.36 names; the older *_Usable names are silently ignored.
constexpr const char* kOldLibm = "GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX512F,-AVX2,-FMA,-AVX";

TEST_F(Portable, EveryCpuLevelAndLibmVariantGivesTheSameFrames) {
  const std::string model = shell_quote(std::string(FLYTHROUGH_SOURCE_DIR) + "/../shared/gltf/CesiumMan/CesiumMan.glb");
  const std::map<std::string, std::string> shots = {
      {"default shot", "--frames 0-2 --resolution 160x90"},
      {"CesiumMan (skinned, textured), path", model + " --frames 0-1 --resolution 96x96 --integrator path"}};
  const std::vector<std::string> levels = isas();
  ASSERT_FALSE(levels.empty());
  for (const auto& [what, args] : shots) {
    const std::string reference = checksums("--portable " + args);
    for (const std::string& isa : levels) {
      EXPECT_EQ(checksums("--portable --embree-config max_isa=" + isa + " " + args), reference) << what << ", as an " << isa << " CPU";
      const std::string native = checksums("--embree-config max_isa=" + isa + " " + args);
      std::printf("[ report   ] %s, native %s: %s\n", what.c_str(), isa.c_str(), native == reference ? "same as portable" : "differs from portable");
    }
    EXPECT_EQ(checksums("--portable " + args, kOldLibm), reference) << what << ", with glibc's pre-AVX maths";
    EXPECT_EQ(checksums("--portable --embree-config max_isa=sse2 " + args, kOldLibm), reference) << what;
  }
  std::printf("[ report   ] CPU levels simulated: %zu (%s ... %s)\n", levels.size(), levels.front().c_str(), levels.back().c_str());
  // Whether the narrowing changed glibc's results here (on CPUs without FMA or AVX2 it cannot):
  // where it did, the equal checksums above show the frames do not depend on them.
  const auto native = sh(shell_quote(LIBM_PROBE_EXE)), narrowed = sh(std::string(kOldLibm) + " " + shell_quote(LIBM_PROBE_EXE));
  ASSERT_EQ(native.code, 0);
  ASSERT_EQ(narrowed.code, 0);
  std::printf("[ report   ] glibc's sin/cos/exp/log/pow/atan2 under %s: %s\n", kOldLibm,
              native.out == narrowed.out ? "the same bits (nothing to narrow on this CPU)" : "other bits for some arguments");
}

TEST_F(Portable, TheManifestRecordsModeIsaAndCpu) {
  ASSERT_EQ(run("render --portable --frames 0-1 --resolution 32x18 --out out -q").code, 0);
  const std::string m = cli_support::slurp(dir_ / "out/manifest.json");
  EXPECT_NE(m.find("\"portable\": true"), std::string::npos) << m;
  EXPECT_NE(m.find("\"isa\":\"sse2\""), std::string::npos) << m;
  EXPECT_NE(m.find("\"cpu\":\"" + app::cpu_model() + "\""), std::string::npos) << m;
  // verify renders in the manifest's mode without being told.
  const auto v = run("verify out/manifest.json");
  EXPECT_EQ(v.code, 0) << v.out << v.err;
  // The shot file's output.portable does the same as --portable, and portable frames are another
  // shot's than native ones (their hash differs): a native render into the directory is refused.
  std::ofstream(dir_ / "shot.json") << R"({"scene": {"builtin": "city"}, "camera": {"path": {"type": "linear",
      "points": [[0, 2, 30], [0, 2, 10]]}, "timing": {"duration": 1}, "look": {"mode": "tangent"}},
      "output": {"dir": "shot_out", "portable": true, "resolution": [32, 18]}})";
  ASSERT_EQ(run("render shot.json --frames 0 -q").code, 0);
  EXPECT_NE(cli_support::slurp(dir_ / "shot_out/manifest.json").find("\"isa\":\"sse2\""), std::string::npos);
  const auto native = run("render --frames 0-1 --resolution 32x18 --out out -q");
  EXPECT_EQ(native.code, 1) << native.err;
}

TEST_F(Portable, VerifyOfANativeManifestFromAnotherIsaNamesTheLikelyCause) {
  const std::string here = app::embree_isa({});
  if (here == "sse2") GTEST_SKIP() << "this CPU's best Embree ISA is SSE2: no other ISA to compare with";
  // Rendered as an SSE2 machine would in native mode, verified with this machine's kernels.
  ASSERT_EQ(run("render --embree-config max_isa=sse2 --frames 0-2 --resolution 160x90 --out out -q").code, 0);
  const auto v = run("verify out/manifest.json");
  if (v.code == 0) GTEST_SKIP() << "sse2 and " << here << " kernels gave the same frames here: nothing to explain";
  EXPECT_EQ(v.code, 1);
  EXPECT_NE(v.err.find("rendered in native mode with Embree's sse2 kernels, this machine uses " + here), std::string::npos) << v.err;
  EXPECT_NE(v.err.find("--portable"), std::string::npos) << v.err;
  // In portable mode there is nothing to explain.
  ASSERT_EQ(run("render --portable --frames 0-2 --resolution 160x90 --out pout -q").code, 0);
  EXPECT_EQ(run("verify pout/manifest.json").err.find("likely cause"), std::string::npos);
}

TEST_F(Portable, EmbreeConfigErrorsAreInputErrors) {
  struct Case {
    std::string args, message;
  };
  for (const Case& c : std::vector<Case>{
           {"--portable --embree-config isa=avx2", "isa=avx2 conflicts with --portable, which pins isa=sse2"},
           {"--embree-config frobnicate=3", "\"frobnicate=3\" is not one of Embree's key=value settings"},
           {"--embree-config max_isa=avx3", "max_isa: expected sse2, sse4.2, avx, avx2 or avx512, got \"avx3\""},
           {"--embree-config 'max_isa=avx2;rm'", "expected comma-separated key=value tokens"}}) {
    for (const std::string command : {"render --frames 0 --out o", "compare --framing focus --frames 0-1 --out c"}) {
      const auto r = run(command + " " + c.args);
      EXPECT_EQ(r.code, 2) << command << " " << c.args << "\n" << r.err;
      EXPECT_NE(r.err.find("flythrough: --embree-config: " + c.message), std::string::npos) << r.err;
    }
  }
}

}  // namespace
