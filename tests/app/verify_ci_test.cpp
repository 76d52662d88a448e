// verify as a CI step: a golden manifest against frames rendered elsewhere (--against), within
// tolerances, with JUnit and JSON-lines reports and progress.
#include "tests/app/cli_support.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

using cli_support::CliTest;
using cli_support::Result;
using cli_support::slurp;
namespace fs = std::filesystem;

class VerifyCi : public CliTest {
 protected:
  VerifyCi() : CliTest("flythrough_verify_ci_test") {}

  // A golden manifest in g/ (portable, 4 frames) and the same frames rendered again into ci/.
  void SetUp() override {
    CliTest::SetUp();
    ASSERT_EQ(run("render --portable --frames 0-3 --resolution 64x36 --out g -q --no-contact-sheet").code, 0);
    ASSERT_EQ(run("render --portable --frames 0-3 --resolution 64x36 --out ci -q --no-contact-sheet").code, 0);
  }

  // Adds `delta` to R of pixel (x, 0) of the EXR file, keeping everything else.
  static void nudge(const fs::path& file, float delta, int x) {
    auto in = OIIO::ImageInput::open(file.string());
    ASSERT_TRUE(in);
    OIIO::ImageSpec spec = in->spec();
    std::vector<float> px(static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height) * static_cast<std::size_t>(spec.nchannels));
    ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data()));
    in->close();
    px[static_cast<std::size_t>(x * spec.nchannels)] += delta;
    auto out = OIIO::ImageOutput::create(file.string());
    ASSERT_TRUE(out && out->open(file.string(), spec));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
    out->close();
  }
};

TEST_F(VerifyCi, AgainstADirectoryChecksItsFramesWithTheGoldenManifestAlone) {
  for (const auto& e : fs::directory_iterator(dir_ / "g")) {
    if (e.path().extension() == ".exr") fs::remove(e.path());  // a golden manifest is kept without its images
  }
  Result r = run("verify g/manifest.json --against ci");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(r.out, "ci/frame.0000.exr  OK\nci/frame.0001.exr  OK\nci/frame.0002.exr  OK\nci/frame.0003.exr  OK\n");
  EXPECT_NE(r.err.find("4 OK, 0 within tolerance, 0 mismatch, 0 missing (frames in another directory)"), std::string::npos) << r.err;

  nudge(dir_ / "ci/frame.0002.exr", 0.5f, 3);
  fs::remove(dir_ / "ci/frame.0003.exr");
  r = run("verify g/manifest.json --against ci");
  EXPECT_EQ(r.code, 1);
  // Measured against the manifest's thumbnail: one pixel of 64x36 moved by 0.5 (to the nearest
  // half) moves its cell's mean (an 8x8-pixel cell) by 0.5 / 64 and the channel mean by 0.5 / 2304.
  EXPECT_TRUE(std::regex_search(r.out, std::regex("ci/frame\\.0002\\.exr  MISMATCH  file != manifest; against the manifest thumbnail \\(8x5 cells "
                                                  "and channel means\\): max abs diff 0\\.0078")))
      << r.out;
  EXPECT_NE(r.out.find("ci/frame.0003.exr  MISSING\n"), std::string::npos) << r.out;

  // Tolerances: wide enough passes (WITHIN, exit 0 when nothing is missing), too tight fails, and
  // the differing fraction needs a whole golden image.
  ASSERT_EQ(run("render --portable --frames 3 --resolution 64x36 --out ci -q --no-contact-sheet").code, 0);
  r = run("verify g/manifest.json --against ci --max-abs-diff 0.01 --min-psnr 30");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("ci/frame.0002.exr  WITHIN  file != manifest; against the manifest thumbnail"), std::string::npos) << r.out;
  r = run("verify g/manifest.json --against ci --max-abs-diff 0.001");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("; outside the tolerance: max abs diff above 0.001"), std::string::npos) << r.out;
  r = run("verify g/manifest.json --against ci --max-differing-fraction 0.5");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("--max-differing-fraction needs a whole reference image"), std::string::npos) << r.out;
}

TEST_F(VerifyCi, WithTheGoldenImagesAtHandTolerancesUseEveryPixel) {
  nudge(dir_ / "ci/frame.0001.exr", 0.25f, 5);
  Result r = run("verify g/manifest.json --against ci");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(std::regex_search(r.out, std::regex("ci/frame\\.0001\\.exr  MISMATCH  file != manifest; against the golden image: max abs diff "
                                                  "0\\.25 \\(R at 5,0\\), PSNR [0-9.]+ dB, 1 values differ, differing fraction 0\\.000109")))
      << r.out;
  EXPECT_TRUE(fs::exists(dir_ / "g/verify-diff/frame.0001.diff.exr"));
  // 1 of 64 x 36 x 4 values differs.
  EXPECT_EQ(run("verify g/manifest.json --against ci --max-differing-fraction 0.0002").code, 0);
  EXPECT_EQ(run("verify g/manifest.json --against ci --max-differing-fraction 0.0001").code, 1);
  EXPECT_EQ(run("verify g/manifest.json --against ci --max-abs-diff 0.25").code, 0);
  EXPECT_EQ(run("verify g/manifest.json --against ci --max-abs-diff 0.2499").code, 1);
  EXPECT_EQ(run("verify g/manifest.json --against ci --min-psnr 200").code, 1);
  // Bad combinations and values are input errors.
  EXPECT_EQ(run("verify g/manifest.json --against ci --files").code, 2);
  EXPECT_EQ(run("verify g/manifest.json --against nowhere").code, 2);
  EXPECT_EQ(run("verify g/manifest.json --against ci --max-differing-fraction 2").code, 2);
  EXPECT_EQ(run("verify g/manifest.json --against ci --max-abs-diff -1").code, 2);
}

TEST_F(VerifyCi, JunitAndJsonLinesReportEveryFrame) {
  nudge(dir_ / "ci/frame.0001.exr", 0.25f, 5);
  fs::remove(dir_ / "ci/frame.0003.exr");
  const Result r = run("verify g/manifest.json --against ci --junit report.xml --log-json frames.jsonl");
  EXPECT_EQ(r.code, 1);
  const std::string xml = slurp(dir_ / "report.xml");
  EXPECT_EQ(xml.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites tests=\"4\" failures=\"2\"", 0), 0u) << xml;
  EXPECT_NE(xml.find("<testsuite name=\"flythrough verify g/manifest.json\" tests=\"4\" failures=\"2\" errors=\"0\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<testcase classname=\"flythrough.verify\" name=\"frame.0000.exr\" file=\"ci/frame.0000.exr\" time=\""), std::string::npos);
  EXPECT_TRUE(std::regex_search(xml, std::regex("name=\"frame\\.0001\\.exr\"[^>]*>\\s*<failure message=\"MISMATCH: file != manifest; against the "
                                                "golden image: max abs diff 0\\.25 \\(R at 5,0\\)[^\"]*\" type=\"MISMATCH\">")))
      << xml;
  EXPECT_TRUE(std::regex_search(xml, std::regex("name=\"frame\\.0003\\.exr\"[^>]*>\\s*<failure message=\"MISSING\" type=\"MISSING\">"))) << xml;
  EXPECT_EQ(std::count(xml.begin(), xml.end(), '<') , std::count(xml.begin(), xml.end(), '>'));
  std::istringstream lines(slurp(dir_ / "frames.jsonl"));
  std::vector<nlohmann::json> rows;
  for (std::string line; std::getline(lines, line);) rows.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0]["status"], "ok");
  EXPECT_EQ(rows[0]["expected"], rows[0]["actual"]);
  EXPECT_EQ(rows[1]["status"], "mismatch");
  EXPECT_EQ(rows[1]["reference"], "golden image");
  EXPECT_DOUBLE_EQ(rows[1]["max_abs_diff"].get<double>(), 0.25);
  EXPECT_NEAR(rows[1]["differing_fraction"].get<double>(), 1.0 / (64 * 36 * 4), 1e-12);
  EXPECT_NE(rows[1]["expected"], rows[1]["actual"]);
  EXPECT_EQ(rows[3]["status"], "missing");
  // "-": the JSON lines on stdout, the text report on stderr.
  const Result s = run("verify g/manifest.json --against ci --log-json -");
  EXPECT_EQ(nlohmann::json::parse(s.out.substr(0, s.out.find('\n')))["frame"], 0);
  EXPECT_NE(s.err.find("ci/frame.0000.exr  OK"), std::string::npos) << s.err;
}

TEST_F(VerifyCi, RenderingAgainShowsProgress) {
  const Result r = run("verify g/manifest.json");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  for (const char* step : {"frame 1/4", "frame 4/4"}) EXPECT_NE(r.err.find(step), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ETA"), std::string::npos) << r.err;
  EXPECT_EQ(run("verify g/manifest.json -q").err, "");
}

}  // namespace
