// End-to-end: motion blur (output.shutter) and depth of field (camera.lens) through the
// command line: a still camera with the shutter open renders the frames of shutter 0 bit for
// bit, a fast pass and an animated glTF model blur, a lens changes the picture, `verify`
// re-renders both exactly, and the shot hash tells them apart.
#include "tests/app/cli_support.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

class CameraEffects : public cli_support::CliTest {
 protected:
  CameraEffects() : CliTest("camera_effects") {}

  // A shot file in dir_ with `camera` (JSON members of the camera block) and `output` members.
  fs::path shot(const std::string& name, const std::string& camera, const std::string& output,
                const std::string& scene = R"({"builtin": "city"})") const {
    const fs::path p = dir_ / (name + ".json");
    std::ofstream(p) << R"({"scene": )" << scene << R"(, "camera": {)" << camera << R"(}, "output": {"fps": 4, "resolution": [64, 36], "spp": 4, )"
                     << output << "}}";
    return p;
  }
  // The frame checksums of a render (`checksum` lines).
  std::string checksums(const fs::path& shot_file, const std::string& out, const std::string& extra = "") const {
    const cli_support::Result r = run(shot_file.string() + " --quiet --no-contact-sheet --out " + out + " --frames 0-1 " + extra);
    EXPECT_EQ(r.code, 0) << r.err;
    const cli_support::Result c = run("checksum " + out);
    EXPECT_EQ(c.code, 0) << c.err;
    std::string lines;
    for (std::size_t a = 0, b; (b = c.out.find('\n', a)) != std::string::npos; a = b + 1) {
      const std::string line = c.out.substr(a, b - a);
      lines += line.substr(line.rfind(' ') + 1) + "\n";
    }
    return lines;
  }
  cli_support::Result run(const std::string& args) const { return CliTest::run(args.rfind("checksum", 0) == 0 || args.rfind("verify", 0) == 0 ? args : "render " + args); }
};

const char* kStill = R"("path": {"type": "linear", "points": [[0, 3, 30], [0, 3, 10]]}, "timing": {"speed": [[0, 0]], "duration": 2})";
const char* kFast = R"("path": {"type": "linear", "points": [[-30, 3, 18], [30, 3, 18]]}, "timing": {"duration": 1})";

TEST_F(CameraEffects, AStillCameraWithTheShutterOpenMatchesShutterZeroBitForBit) {
  const std::string off = checksums(shot("off", kStill, R"("integrator": "path", "shutter": 0)"), "off");
  const std::string on = checksums(shot("on", kStill, R"("integrator": "path", "shutter": [-0.25, 0.25])"), "on");
  EXPECT_EQ(off, on);
  ASSERT_FALSE(off.empty());
  // The shot hash records the shutter: the two manifests are of different shots.
  auto hash = [&](const char* out) {
    const std::string m = cli_support::slurp(dir_ / out / "manifest.json");
    const std::size_t at = m.find("\"shot_hash\": \"");
    return at == std::string::npos ? std::string() : m.substr(at + 14, 64);
  };
  ASSERT_EQ(hash("off").size(), 64u);
  EXPECT_NE(hash("off"), hash("on"));
}

TEST_F(CameraEffects, AFastPassBlursAndVerifiesExactly) {
  const std::string sharp = checksums(shot("sharp", kFast, R"("shutter": 0)"), "sharp");
  const std::string blurred = checksums(shot("blur", kFast, R"("shutter": [-0.5, 0.5], "motion_steps": 2)"), "blur");
  EXPECT_NE(sharp, blurred);
  const cli_support::Result v = run("verify " + (dir_ / "blur" / "manifest.json").string());
  EXPECT_EQ(v.code, 0) << v.out << v.err;
}

TEST_F(CameraEffects, AnAnimatedModelBlursThroughEmbreeTimeSteps) {
  const std::string model = (fs::path(FLYTHROUGH_SOURCE_DIR) / ".." / "shared" / "gltf" / "BoxAnimated" / "BoxAnimated.glb").string();
  const std::string scene = R"({"gltf": ")" + model + R"("})";
  // A still camera: only the model's animation can blur.
  const char* cam = R"("path": {"type": "linear", "points": [[0, 1, 6], [0, 1, 5.9]]}, "timing": {"speed": [[0, 0]], "duration": 2}, "look": {"mode": "focus", "target": [0, 0.5, 0]})";
  const std::string sharp = checksums(shot("box0", cam, R"("shutter": 0)", scene), "box0");
  const std::string blurred = checksums(shot("box1", cam, R"("shutter": [0, 0.5], "motion_steps": 4)", scene), "box1");
  EXPECT_NE(sharp, blurred);
  const cli_support::Result v = run("verify " + (dir_ / "box1" / "manifest.json").string());
  EXPECT_EQ(v.code, 0) << v.out << v.err;
}

TEST_F(CameraEffects, ALensChangesThePictureAndVerifiesExactly) {
  const char* pinhole = R"("path": {"type": "linear", "points": [[0, 3, 30], [0, 3, 20]]}, "timing": {"duration": 2}, "look": {"mode": "focus", "target": [0, 5, 0]})";
  const std::string lens = std::string(pinhole) + R"(, "lens": {"aperture_f_stop": 1.4, "focal_length_mm": 35, "focus_distance": "target"})";
  EXPECT_NE(checksums(shot("pin", pinhole, R"("shutter": 0)"), "pin"), checksums(shot("lens", lens, R"("shutter": 0)"), "lens"));
  const cli_support::Result v = run("verify " + (dir_ / "lens" / "manifest.json").string());
  EXPECT_EQ(v.code, 0) << v.out << v.err;
}

TEST_F(CameraEffects, ExportSaysItLeavesTheLensAndShutterOut) {
  const std::string lens = std::string(kFast) + R"(, "look": {"mode": "focus", "target": [0, 0, 0]}, "lens": {"aperture_radius": 0.05})";
  const cli_support::Result r = CliTest::run("export " + shot("ex", lens, R"("shutter": [-0.25, 0.25])").string() + " --out ex.glb");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("camera.lens is not exported"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("output.shutter is not exported"), std::string::npos) << r.err;
  const cli_support::Result plain = CliTest::run("export " + shot("ex0", kFast, R"("shutter": 0)").string() + " --out ex0.glb");
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_EQ(plain.err.find("not exported"), std::string::npos) << plain.err;
}

TEST_F(CameraEffects, BadShutterAndLensValuesNameTheirJsonPath) {
  struct Case {
    std::string camera, output, where;
  };
  const std::string focus = std::string(kFast) + R"(, "look": {"mode": "focus", "target": [0, 0, 0]})";
  const Case cases[] = {
      {kFast, R"("shutter": [0.5, 0.2])", "/output/shutter"},
      {kFast, R"("shutter": [-1, 1])", "/output/shutter"},
      {kFast, R"("shutter": "open")", "/output/shutter"},
      {kFast, R"("shutter": [-0.25, 0.25], "motion_steps": 1)", "/output/motion_steps"},
      {focus + R"(, "lens": {"aperture_radius": "wide"})", R"("shutter": 0)", "/camera/lens/aperture_radius"},
      {focus + R"(, "lens": {"aperture_f_stop": 2, "focus_distance": -3})", R"("shutter": 0)", "/camera/lens/focus_distance"},
  };
  for (const Case& c : cases) {
    const cli_support::Result r = run(shot("bad", c.camera, c.output).string() + " --quiet --out bad");
    EXPECT_EQ(r.code, 2) << c.where;
    EXPECT_NE(r.err.find(c.where), std::string::npos) << r.err;
  }
}

}  // namespace
