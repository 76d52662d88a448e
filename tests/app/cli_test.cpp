// End-to-end tests: run the flythrough executable as a user would.
#include "tests/app/cli_support.h"
#include "scenes/builtin_scenes.h"
#include "scenes/gltf_loader.h"

#include <OpenImageIO/imageio.h>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using cli_support::Result;
using cli_support::slurp;

class Cli : public cli_support::CliTest {
 protected:
  Cli() : CliTest("cli") {}

  // A tiny shot: 3 frames of 64 x 36 at 2 spp through the built-in city.
  fs::path write_shot(const std::string& name, const std::string& extra_camera = "") const {
    const fs::path p = dir_ / name;
    std::ofstream(p) << R"({
  "scene": {"builtin": "city"},
  "camera": {
    "path": {"type": "catmull-rom", "points": [[18, 12, 60], [18, 8, 20], [0, 10, 22]]},
    "timing": {"duration": 0.125, "ease": "sine")" << extra_camera << R"(},
    "look": {"mode": "focus", "target": [0, 8.5, 0]},
    "fov_y": 60
  },
  "output": {"dir": "frames", "name": "shot.###.exr", "fps": 24, "resolution": [64, 36], "spp": 2}
})";
    return p;
  }

  std::set<std::string> files_in(const fs::path& d) const {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(d)) names.insert(e.path().filename().string());
    return names;
  }
};

std::vector<float> read_pixels(const fs::path& p, OIIO::ImageSpec* spec_out = nullptr) {
  auto in = OIIO::ImageInput::open(p.string());
  EXPECT_TRUE(in) << p;
  if (!in) return {};
  const OIIO::ImageSpec spec = in->spec();
  if (spec_out) *spec_out = spec;
  std::vector<float> px(static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height) *
                        static_cast<std::size_t>(spec.nchannels));
  EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data()));
  return px;
}

TEST_F(Cli, RenderWritesExactlyTheExpectedFramesWithMetadata) {
  const fs::path shot = write_shot("tiny.json");
  const Result r = run("render '" + shot.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("frames"), std::string::npos) << r.out;  // says where the frames are
  EXPECT_NE(r.err.find("frame 3/3"), std::string::npos) << r.err;  // progress
  const fs::path frames = dir_ / "frames";  // relative to the shot file
  EXPECT_EQ(files_in(frames), (std::set<std::string>{"shot.000.exr", "shot.001.exr", "shot.002.exr", "contact_sheet.png", "manifest.json", ".manifest.json.lock", ".manifest.json.journal"}));
  std::vector<float> first;
  for (int f = 0; f < 3; ++f) {
    OIIO::ImageSpec spec;
    const std::vector<float> px = read_pixels(frames / ("shot.00" + std::to_string(f) + ".exr"), &spec);
    EXPECT_EQ(spec.width, 64);
    EXPECT_EQ(spec.height, 36);
    ASSERT_EQ(spec.nchannels, 4);
    EXPECT_EQ(spec.channelnames, (std::vector<std::string>{"R", "G", "B", "A"}));
    EXPECT_EQ(spec.format, OIIO::TypeDesc::HALF);
    EXPECT_EQ(spec.get_string_attribute("compression"), "piz");
    EXPECT_NE(spec.find_attribute("worldToCamera"), nullptr);
    EXPECT_NE(spec.find_attribute("worldToNDC"), nullptr);
    EXPECT_NE(spec.find_attribute("framesPerSecond"), nullptr);
    EXPECT_EQ(spec.get_int_attribute("flythrough:frame", -1), f);
    ASSERT_FALSE(px.empty());
    for (float v : px) ASSERT_TRUE(std::isfinite(v));
    const auto [lo, hi] = std::minmax_element(px.begin(), px.end());
    EXPECT_LT(*lo + 0.05f, *hi);  // not constant
    if (f == 0) first = px;
    else EXPECT_NE(px, first);  // the camera moves
  }
}

TEST_F(Cli, TypoInAShotKeyFailsNamingItAndWritesNothing) {
  const fs::path shot = write_shot("typo.json", R"(, "ease_inn": 0.05)");
  const Result r = run("render '" + shot.string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("typo.json: /camera/timing/ease_inn: unknown key 'ease_inn' (did you mean 'ease_in'?)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;  // one clear message
  EXPECT_FALSE(fs::exists(dir_ / "frames"));
}

TEST_F(Cli, FramesAndOutOptionsOverrideTheShot) {
  const fs::path shot = write_shot("tiny.json");
  const Result r = run("render '" + shot.string() + "' --frames 1-2 --out '" + (dir_ / "o").string() +
                       "' --quiet --no-contact-sheet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_EQ(files_in(dir_ / "o"), (std::set<std::string>{"shot.001.exr", "shot.002.exr", "manifest.json", ".manifest.json.lock", ".manifest.json.journal"}));
  // A frame does not depend on the range it was rendered in.
  ASSERT_EQ(run("render '" + shot.string() + "' --frames 2 -q --out '" + (dir_ / "alone").string() + "'").code, 0);
  EXPECT_EQ(read_pixels(dir_ / "o" / "shot.002.exr"), read_pixels(dir_ / "alone" / "shot.002.exr"));
}

TEST_F(Cli, OneThreadAndAllThreadsGiveBitIdenticalFrames) {
  const fs::path shot = write_shot("tiny.json");
  ASSERT_EQ(run("render '" + shot.string() + "' --frames 1 --threads 1 --quiet --out '" + (dir_ / "t1").string() + "'").code, 0);
  ASSERT_EQ(run("render '" + shot.string() + "' --frames 1 --quiet --out '" + (dir_ / "tn").string() + "'").code, 0);
  EXPECT_EQ(read_pixels(dir_ / "t1" / "shot.001.exr"), read_pixels(dir_ / "tn" / "shot.001.exr"));
  EXPECT_EQ(slurp(dir_ / "t1" / "shot.001.exr"), slurp(dir_ / "tn" / "shot.001.exr"));  // same bytes too
}

TEST_F(Cli, UnwritableOutputDirectoryIsAClearErrorWithCode1) {
  const fs::path shot = write_shot("tiny.json");
  std::ofstream(dir_ / "a_file") << "not a directory";
  const fs::path out = dir_ / "a_file" / "frames";
  const Result r = run("render '" + shot.string() + "' --quiet --out '" + out.string() + "'");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(out.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cannot create output directory"), std::string::npos) << r.err;
}

TEST_F(Cli, AModelFileIsFlownAroundWithOverrides) {
  const std::string box = std::string(FLYTHROUGH_SOURCE_DIR) + "/../shared/gltf/Box/Box.glb";
  const Result r = run("render '" + box + "' --frames 0-1 --resolution 48x32 --spp 2 --fps 12 -q --out '" + (dir_ / "box").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(files_in(dir_ / "box"), (std::set<std::string>{"frame.0000.exr", "frame.0001.exr", "contact_sheet.png", "manifest.json", ".manifest.json.lock", ".manifest.json.journal"}));
  OIIO::ImageSpec spec;
  const std::vector<float> px = read_pixels(dir_ / "box" / "frame.0000.exr", &spec);
  EXPECT_EQ(spec.width, 48);
  EXPECT_EQ(spec.height, 32);
  EXPECT_EQ(static_cast<const int*>(spec.find_attribute("framesPerSecond")->data())[0], 12);
  // The box is in the middle of the frame: the centre pixel sees it (alpha 1), a corner does not.
  EXPECT_EQ(px[(16 * 48 + 24) * 4 + 3], 1.0f);
  EXPECT_EQ(px[3], 0.0f);
  EXPECT_EQ(run("render '" + box + "' --resolution 10by10").code, 2);
  // AOVs from the command line land in the same EXR.
  ASSERT_EQ(run("render '" + box + "' --frames 0 --resolution 16x16 --aovs depth,id -q --no-contact-sheet --out '" +
                (dir_ / "aov").string() + "'").code, 0);
  OIIO::ImageSpec aov_spec;
  read_pixels(dir_ / "aov" / "frame.0000.exr", &aov_spec);
  EXPECT_GE(aov_spec.channelindex("Z"), 0);
  EXPECT_GE(aov_spec.channelindex("id.object"), 0);
  EXPECT_LT(aov_spec.channelindex("N.X"), 0);
  EXPECT_EQ(run("render '" + box + "' --aovs depth,colour").code, 2);
  const Result bad = run("render '" + box + "' --integrator magic");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("magic"), std::string::npos);
}

TEST_F(Cli, ATexturedModelShowsItsTextureColours) {
  const std::string box = std::string(FLYTHROUGH_SOURCE_DIR) + "/../shared/gltf/BoxTextured/BoxTextured.glb";
  ASSERT_EQ(run("render '" + box + "' --frames 20 --resolution 96x72 --integrator preview --aovs albedo -q --no-contact-sheet --out '" +
                (dir_ / "tex").string() + "'").code, 0);
  OIIO::ImageSpec spec;
  const std::vector<float> px = read_pixels(dir_ / "tex" / "frame.0020.exr", &spec);
  const int r = spec.channelindex("albedo.R"), g = spec.channelindex("albedo.G"), b = spec.channelindex("albedo.B");
  ASSERT_GE(r, 0);
  int green = 0, blue = 0;
  for (std::size_t i = 0; i + static_cast<std::size_t>(spec.nchannels) <= px.size(); i += static_cast<std::size_t>(spec.nchannels)) {
    const float cr = px[i + static_cast<std::size_t>(r)], cg = px[i + static_cast<std::size_t>(g)], cb = px[i + static_cast<std::size_t>(b)];
    green += cg > cr + 0.1f && cg > cb;
    blue += cb > cr + 0.2f;
  }
  EXPECT_GT(green, 10);
  EXPECT_GT(blue, 10);
}

TEST_F(Cli, BadCommandLinesExitWithCode2) {
  EXPECT_EQ(run("render --frames 5-2").code, 2);
  EXPECT_EQ(run("render --frames abc").code, 2);
  EXPECT_EQ(run("render /nonexistent.json").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("render --frames 0-99999999999 --out '" + (dir_ / "x").string() + "'").code, 2);
  EXPECT_FALSE(fs::exists(dir_ / "x"));
}

TEST_F(Cli, HelpExplainsEveryOption) {
  const Result top = run("--help");
  EXPECT_EQ(top.code, 0);
  EXPECT_NE(top.out.find("render"), std::string::npos);
  EXPECT_NE(top.out.find("poses"), std::string::npos);
  const Result r = run("render --help");
  EXPECT_EQ(r.code, 0);
  for (const char* opt : {"--frames", "--threads", "--out", "--quiet", "--no-contact-sheet", "shot"}) {
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
  }
}

TEST_F(Cli, PosesPrintsTheDocumentedColumns) {
  const fs::path shot = write_shot("tiny.json");
  const Result r = run("poses '" + shot.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string header, row;
  std::getline(lines, header);
  EXPECT_EQ(header, "frame,time,distance,px,py,pz,qw,qx,qy,qz,fx,fy,fz,ux,uy,uz,fov_y,aperture_radius,focus_distance");
  int rows = 0;
  while (std::getline(lines, row)) {
    EXPECT_EQ(std::count(row.begin(), row.end(), ','), 18);
    ++rows;
  }
  EXPECT_EQ(rows, 3);
  EXPECT_NE(r.out.find("\n0,0,0,18,12,60,"), std::string::npos) << r.out;
}

TEST_F(Cli, ExportWritesTheDeformedSceneAndTheCameraAsGltf) {
  const fs::path shot = dir_ / "tower.json";
  std::ofstream(shot) << R"({"scene": {"builtin": "tower"},
    "camera": {"path": {"type": "linear", "points": [[0, 10, 40], [10, 10, 40]]}, "timing": {"duration": 1}, "fov_y": 40},
    "deform": [{"type": "taper", "target": "tower", "profile": "linear", "end_scale": [[0, 1], [1, 0.5]]}],
    "output": {"fps": 8, "resolution": [64, 32]}})";
  Result r = run("export '" + shot.string() + "' --time 1 --out '" + (dir_ / "scene.glb").string() + "' --animation");
  ASSERT_EQ(r.code, 0) << r.err;
  const scenes::GltfScene g = scenes::load_gltf(dir_ / "scene.glb");
  EXPECT_EQ(g.desc.triangle_count(), scenes::builtin_scene("tower").triangle_count());
  // At t = 1 the tower's top is half as wide: the roof's vertices are within 1.05 m of the axis.
  float top_half_width = 0.0f, top = 0.0f;
  for (const auto& m : g.desc.meshes)
    for (const auto& p : m.positions) top = std::max(top, p.y);
  for (const auto& m : g.desc.meshes)
    for (const auto& p : m.positions)
      if (p.y > top - 0.01f) top_half_width = std::max(top_half_width, std::abs(p.x));
  EXPECT_NEAR(top_half_width, 1.05f, 0.01f);
  ASSERT_EQ(g.cameras.size(), 1u);
  EXPECT_LT(glm::distance(g.cameras[0].position, glm::dvec3(10, 10, 40)), 1e-5);  // the pose at t = 1
  EXPECT_NEAR(g.cameras[0].yfov_rad, glm::radians(40.0), 1e-6);
  EXPECT_TRUE(g.motion.animated());  // the camera path, one key per frame
  EXPECT_EQ(g.motion.channels.size(), 2u);
  for (const auto& c : g.motion.channels) EXPECT_EQ(c.curve.key_count(), 8u);
  // Bad output names are input errors, and nothing is written.
  r = run("export '" + shot.string() + "' --out '" + (dir_ / "scene.txt").string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(dir_ / "scene.txt"));
}

TEST_F(Cli, AnimatedModelsLogTheirSceneUpdatePerFrame) {
  const fs::path model = fs::path(FLYTHROUGH_SOURCE_DIR) / ".." / "shared" / "gltf" / "BoxAnimated" / "BoxAnimated.glb";
  const Result r = run("render '" + model.string() + "' --frames 0-2 --resolution 16x9 --spp 1 --integrator preview --out '" +
                       (dir_ / "o").string() + "' --log-json '" + (dir_ / "log.jsonl").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  std::size_t lines = 0;
  for (std::size_t at = r.err.find("update "); at != std::string::npos; at = r.err.find("update ", at + 1)) ++lines;
  EXPECT_EQ(lines, 3u) << r.err;  // one per frame on the progress line
  EXPECT_NE(r.err.find(" instances, "), std::string::npos) << r.err;
  const std::string log = slurp(dir_ / "log.jsonl");
  EXPECT_NE(log.find("\"update\""), std::string::npos) << log;
  EXPECT_NE(r.err.find("scene updates (glTF animation"), std::string::npos) << r.err;
}

TEST_F(Cli, CompareFliesAroundAModelFileToo) {
  const fs::path model = fs::path(FLYTHROUGH_SOURCE_DIR) / ".." / "shared" / "gltf" / "Box" / "Box.glb";
  const Result r = run("compare '" + model.string() + "' --framing focus,tangent+rmf --samples 2 --cell-width 32 -q --out '" +
                       (dir_ / "cmp").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = slurp(dir_ / "cmp" / "metrics.csv");
  EXPECT_NE(csv.find("\nfocus,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\ntangent+rmf,"), std::string::npos) << csv;
  EXPECT_TRUE(fs::exists(dir_ / "cmp" / "contact_sheet.png"));
}

}  // namespace
