// Command-line mistakes get one line in the house style (flythrough: ...), exit code 2, and a
// suggestion for a mistyped command or option; numbers never wrap around.
#include "app/commands.h"
#include "tests/app/cli_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace {

using cli_support::CliTest;
namespace fs = std::filesystem;

class CliErrors : public CliTest {
 protected:
  CliErrors() : CliTest("flythrough_cli_errors_test") {}
};

TEST_F(CliErrors, TyposGetASuggestion) {
  struct Case {
    std::string args, err;
  };
  for (const Case& c : std::vector<Case>{
           {"rendr", "flythrough: unknown command \"rendr\"; did you mean \"render\"? (see flythrough --help)\n"},
           {"verfy x.json", "flythrough: unknown command \"verfy\"; did you mean \"verify\"? (see flythrough --help)\n"},
           {"frobnicate", "flythrough: unknown command \"frobnicate\" (see flythrough --help)\n"},
           {"render --frame 0-3", "flythrough: render: unknown option --frame; did you mean \"--frames\"? (see flythrough render --help)\n"},
           {"render --resoluton=64x36", "flythrough: render: unknown option --resoluton; did you mean \"--resolution\"? (see flythrough render --help)\n"},
           {"verify m.json --max-abs 1", "flythrough: verify: unknown option --max-abs; did you mean \"--max-abs-diff\"? (see flythrough verify --help)\n"},
       }) {
    const auto r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_EQ(r.err, c.err) << c.args;
  }
}

TEST_F(CliErrors, BadValuesAreOneHouseStyleLine) {
  for (const std::string args :
       {"render --shard 4294967296/5", "render --shard 5/5", "render --resolution 4294967360x36", "render --resolution 64x", "render --fps nan",
        "render --fps inf", "render --tile-size abc", "render --tile-size 99999999999", "verify", "render --spp x",
        "verify m.json --min-psnr nan"}) {
    const auto r = run(args + " --out o");
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("flythrough: ", 0), 0u) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
  }
  EXPECT_EQ(run("--help").code, 0);
  EXPECT_EQ(run("render --help").code, 0);
}

// #17: limits that only the command line's overrides can break are checked after them, before
// anything renders: a --frames range beyond output.max_frames, a resolution that cannot fit.
TEST_F(CliErrors, OverridesThatBreakALimitAreRefusedBeforeRendering) {
  const auto frames = run("render --frames 0-1000000 --resolution 8x8 --out o");
  EXPECT_EQ(frames.code, 2) << frames.err;
  EXPECT_NE(frames.err.find("the frame range 0-1000000 holds 1000001 frames; the limit is 1000000 frames"), std::string::npos) << frames.err;
  const auto memory = run("render --resolution 16384x16384 --aovs depth,normal,albedo,id --frames 0-0 --out o");
  EXPECT_EQ(memory.code, 2) << memory.err;
  EXPECT_NE(memory.err.find("/output/resolution: 16384x16384 frames with 4 AOVs need about 69.8 GB"), std::string::npos) << memory.err;
  EXPECT_FALSE(fs::exists(dir_ / "o")) << "nothing written";
}


}  // namespace

namespace {

class FrameRange : public cli_support::CliTest {
 protected:
  FrameRange() : CliTest("flythrough_frame_range_test") {}
};

// The default shot is 4 s at 24 fps: frames 0-95.
TEST_F(FrameRange, FramesPastTheShotsEndAreNamedInOneWarning) {
  auto r = run("render --frames 94-97 --resolution 16x9 --spp 1 --integrator preview --out o -q --no-contact-sheet");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("flythrough: warning: frames 96-97 lie past the shot's end (its last frame is 95, at 3.95833 s)"), std::string::npos) << r.err;
  r = run("render --frames 90-95 --resolution 16x9 --spp 1 --integrator preview --out p -q --no-contact-sheet");
  EXPECT_EQ(r.err.find("past the shot's end"), std::string::npos) << r.err;
}

}  // namespace

namespace {

class Answers : public cli_support::CliTest {
 protected:
  Answers() : CliTest("flythrough_answers_test") {}
};

// `poses MODEL.glb` flies the model as `render MODEL.glb` does (it was a JSON syntax error).
TEST_F(Answers, PosesOfAModelFollowTheRenderedCamera) {
  const std::string box = cli_support::shell_quote(std::string(FLYTHROUGH_SOURCE_DIR) + "/../shared/gltf/Box/Box.glb");
  const auto poses = run("poses " + box);
  ASSERT_EQ(poses.code, 0) << poses.err;
  EXPECT_EQ(poses.out.rfind("frame,time,distance,", 0), 0u);
  EXPECT_EQ(std::count(poses.out.begin(), poses.out.end(), '\n'), 1 + 6 * 24) << "6 s at 24 fps, and the header";
}

// A directory with no frames (only a render's hidden temporaries, or nothing) is an answer, not silence.
TEST_F(Answers, ChecksumOfADirectoryWithoutFramesSaysSo) {
  ASSERT_EQ(run("render --frames 0 --resolution 16x9 --spp 1 --integrator preview --out o -q --no-contact-sheet").code, 0);
  fs::create_directories(dir_ / "hidden");
  fs::copy_file(dir_ / "o/frame.0000.exr", dir_ / "hidden/.frame.0000.exr");
  auto r = run("checksum hidden");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("flythrough: hidden: no EXR frames in this directory (1 hidden .exr file skipped"), std::string::npos) << r.err;
  r = run("checksum o hidden");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("o/frame.0000.exr  "), std::string::npos) << r.out;
}

}  // namespace
