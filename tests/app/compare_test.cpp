// End-to-end tests of `flythrough compare`: run the executable as a user would.
#include "tests/app/cli_support.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace {

namespace fs = std::filesystem;

using cli_support::Result;
using cli_support::slurp;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

class Compare : public cli_support::CliTest {
 protected:
  Compare() : CliTest("compare") {}
  void SetUp() override {
    CliTest::SetUp();
    // 12 frames (0.5 s at 24 fps) of 64 x 36 through the built-in city, focused on the dome.
    shot_ = dir_ / "tiny.json";
    std::ofstream(shot_) << R"({
  "scene": {"builtin": "city"},
  "camera": {
    "path": {"type": "catmull-rom", "points": [[18, 12, 60], [18, 8, 20], [0, 10, 22]]},
    "timing": {"duration": 0.5, "ease": "sine"},
    "look": {"mode": "focus", "target": [0, 8.5, 0]},
    "fov_y": 60
  },
  "output": {"dir": "frames", "fps": 24, "resolution": [64, 36], "spp": 2}
})";
  }
  fs::path shot_;
};

// 8-bit RGB pixels of a PNG.
std::vector<unsigned char> read_png(const fs::path& p, int& w, int& h) {
  auto in = OIIO::ImageInput::open(p.string());
  EXPECT_TRUE(in) << p;
  if (!in) return {};
  w = in->spec().width;
  h = in->spec().height;
  std::vector<unsigned char> px(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  EXPECT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data()));
  return px;
}

std::vector<float> read_exr(const fs::path& p) {
  auto in = OIIO::ImageInput::open(p.string());
  EXPECT_TRUE(in) << p;
  if (!in) return {};
  const OIIO::ImageSpec& s = in->spec();
  std::vector<float> px(static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height) * static_cast<std::size_t>(s.nchannels));
  EXPECT_TRUE(in->read_image(0, 0, 0, s.nchannels, OIIO::TypeDesc::FLOAT, px.data()));
  return px;
}

TEST_F(Compare, WritesContactSheetMetricsPlotAndPoses) {
  const fs::path out = dir_ / "cmp";
  const Result r = run("compare '" + shot_.string() + "' --framing shot,secant:2.5,tangent+rmf,tangent+frenet --samples 3 "
                       "--cell-width 32 --out '" + out.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(out)) files.insert(e.path().filename().string());
  EXPECT_EQ(files, (std::set<std::string>{"contact_sheet.png", "contact_sheet.exr", "metrics.csv", "metrics.json", "plot.png",
                                          "poses_shot.csv", "poses_secant_2.5.csv", "poses_tangent_rmf.csv",
                                          "poses_tangent_frenet.csv"}));
  EXPECT_NE(r.err.find("cell 12/12"), std::string::npos) << r.err;  // progress: 4 variants x 3 columns

  // Metrics: the documented columns in order, one row per variant spelled as given.
  const std::vector<std::string> csv = lines(slurp(out / "metrics.csv"));
  ASSERT_EQ(csv.size(), 5u);
  EXPECT_EQ(csv[0].rfind("variant,mean_ang_speed_deg_s,max_ang_speed_deg_s,max_ang_accel_deg_s2,rms_jerk_deg_s3,mean_roll_deg,"
                         "max_roll_deg,flips,max_target_offset_px,mean_travel_angle_deg,max_travel_angle_deg",
                         0),
            0u)
      << csv[0];
  EXPECT_EQ(csv[1].rfind("shot,", 0), 0u);
  EXPECT_EQ(csv[2].rfind("secant:2.5,", 0), 0u);
  EXPECT_EQ(csv[3].rfind("tangent+rmf,", 0), 0u);
  EXPECT_EQ(csv[4].rfind("tangent+frenet,", 0), 0u);
  // The focus variant keeps the target centred (column 9, below one pixel); the others have none.
  auto field = [](const std::string& row, int i) {
    std::stringstream ss(row);
    std::string f;
    for (int k = 0; k <= i; ++k) std::getline(ss, f, ',');
    return f;
  };
  ASSERT_FALSE(field(csv[1], 8).empty());
  EXPECT_LT(std::stod(field(csv[1], 8)), 1.0);
  EXPECT_TRUE(field(csv[2], 8).empty());
  EXPECT_LT(std::stod(field(csv[3], 9)), 1e-6);  // tangent framing: view along the travel
  const std::string json = slurp(out / "metrics.json");
  EXPECT_NE(json.find("\"variant\": \"tangent+frenet\""), std::string::npos);
  EXPECT_NE(json.find("\"max_target_offset_px\": null"), std::string::npos);
  // The table on stdout names every variant.
  for (const char* v : {"shot", "secant:2.5", "tangent+rmf", "tangent+frenet"}) EXPECT_NE(r.out.find(v), std::string::npos) << v;

  // The shot's own framing gives exactly the poses command's output (one shared writer).
  const Result poses = run("poses '" + shot_.string() + "'");
  ASSERT_EQ(poses.code, 0);
  EXPECT_EQ(slurp(out / "poses_shot.csv"), poses.out);
  EXPECT_EQ(lines(slurp(out / "poses_tangent_rmf.csv")).size(), 13u);  // header + 12 frames
  EXPECT_EQ(lines(slurp(out / "poses_tangent_rmf.csv"))[0], lines(poses.out)[0]);
  EXPECT_NE(slurp(out / "poses_tangent_rmf.csv"), poses.out);  // a different framing

  // Contact sheet: 4 rows x 3 columns of 32 x 18 cells, label bands on the left and on top.
  int w = 0, h = 0;
  const std::vector<unsigned char> px = read_png(out / "contact_sheet.png", w, h);
  const int gutter = 4, header = 24, cw = 32, ch = 18;
  EXPECT_EQ(h, header + 4 * (ch + gutter) + gutter);
  const int label_w = w - 3 * (cw + gutter) - gutter;
  EXPECT_GE(label_w, 64);
  EXPECT_NE(json.find("\"label_width\": " + std::to_string(label_w)), std::string::npos);
  auto bright = [&](int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) n += px[(static_cast<std::size_t>(y) * w + x) * 3 + 1] > 128 ? 1 : 0;
    }
    return n;
  };
  for (int row = 0; row < 4; ++row) {
    const int y = header + gutter + row * (ch + gutter);
    EXPECT_GT(bright(0, y, label_w, y + ch), 5) << "row label " << row;
  }
  EXPECT_GT(bright(label_w, 0, w, header), 20);  // column labels (times)
  // The cells hold rendered frames, not the background.
  EXPECT_GT(bright(label_w + gutter, header + gutter, label_w + gutter + cw, header + gutter + ch), 20);
  EXPECT_FALSE(read_exr(out / "contact_sheet.exr").empty());
  int pw = 0, ph = 0;
  EXPECT_FALSE(read_png(out / "plot.png", pw, ph).empty());
  EXPECT_GT(pw, 300);
}

TEST_F(Compare, SheetIsBitIdenticalForAnyThreadCount) {
  const std::string args = "compare '" + shot_.string() + "' --framing focus,tangent --samples 2 --cell-width 32 -q --out '";
  ASSERT_EQ(run(args + (dir_ / "t1").string() + "' --threads 1").code, 0);
  ASSERT_EQ(run(args + (dir_ / "tn").string() + "'").code, 0);
  EXPECT_EQ(read_exr(dir_ / "t1" / "contact_sheet.exr"), read_exr(dir_ / "tn" / "contact_sheet.exr"));
  EXPECT_EQ(slurp(dir_ / "t1" / "metrics.csv"), slurp(dir_ / "tn" / "metrics.csv"));
}

TEST_F(Compare, BadVariantIsOneClearMessageWithCode2AndWritesNothing) {
  const fs::path out = dir_ / "cmp";
  for (const std::string list : {"secant:abc", "focus,tangent+curve"}) {  // more cases: framing_variant_test
    const Result r = run("compare '" + shot_.string() + "' --framing '" + list + "' --out '" + out.string() + "'");
    EXPECT_EQ(r.code, 2) << list;
    EXPECT_EQ(r.err.rfind("flythrough: --framing: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out)) << list;
  }
  EXPECT_EQ(run("compare '" + shot_.string() + "'").code, 2);  // --framing is required
  EXPECT_EQ(run("compare '" + shot_.string() + "' --framing focus --samples 0").code, 2);
}

TEST_F(Compare, AnAnimatedGltfCameraIsRefusedBecauseVariantsCannotChangeIt) {
  // Its poses come from the file (sampled per frame): every variant would be the same camera.
  const fs::path dolly = fs::path(FLYTHROUGH_SOURCE_DIR) / ".." / "shared" / "gltf" / "SimpleDolly" / "simple-dolly.gltf";
  const fs::path shot = dir_ / "dolly.json";
  std::ofstream(shot) << R"({"scene": {"gltf": ")" << dolly.string() << R"(", "use_camera": "Camera"},
                            "camera": {"timing": {"duration": 1}}, "output": {"fps": 4, "resolution": [40, 24]}})";
  const fs::path out = dir_ / "cmp";
  const Result r = run("compare '" + shot.string() + "' --framing focus,tangent --out '" + out.string() + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("/scene/use_camera: the glTF camera \"Camera\" is animated"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "contact_sheet.png"));
}

}  // namespace
