// End-to-end tests of `flythrough morph`: run the executable on EXR images made here.
#include "tests/app/cli_support.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace {

namespace fs = std::filesystem;

using cli_support::Result;

struct Exr {
  int width = 0, height = 0;
  std::vector<std::string> channels;
  std::vector<float> pixels;
};

// A w x h image: a bright square on a coloured background; `alpha` adds an A channel.
void write_image(const fs::path& path, int w, int h, int x0, float r, float g, bool alpha) {
  const int nc = alpha ? 4 : 3;
  std::vector<float> px(static_cast<std::size_t>(w * h * nc));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const bool in = x >= x0 && x < x0 + 8 && y >= 5 && y < 13;
      float* p = &px[static_cast<std::size_t>((y * w + x) * nc)];
      p[0] = in ? 1.0f : r;
      p[1] = in ? 1.0f : g;
      p[2] = static_cast<float>(x) / static_cast<float>(w);
      if (alpha) p[3] = 1.0f;
    }
  }
  auto out = OIIO::ImageOutput::create(path.string());
  ASSERT_TRUE(out);
  OIIO::ImageSpec spec(w, h, nc, OIIO::TypeDesc::HALF);
  ASSERT_TRUE(out->open(path.string(), spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
  ASSERT_TRUE(out->close());
}

Exr read(const fs::path& path) {
  Exr e;
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) return e;
  const OIIO::ImageSpec& s = in->spec();
  e.width = s.width;
  e.height = s.height;
  e.channels = s.channelnames;
  e.pixels.resize(static_cast<std::size_t>(s.width * s.height * s.nchannels));
  in->read_image(0, 0, 0, s.nchannels, OIIO::TypeDesc::FLOAT, e.pixels.data());
  return e;
}

class Morph : public cli_support::CliTest {
 protected:
  Morph() : CliTest("morph") {}
  void SetUp() override {
    CliTest::SetUp();
    write_image(dir_ / "a.exr", 32, 18, 4, 0.2f, 0.1f, true);
    write_image(dir_ / "b.exr", 32, 18, 20, 0.1f, 0.6f, false);
    // The inner columns of a cubic x linear lattice pushed right: the boundary stays, so both
    // lattices cover the whole image.
    std::ofstream(dir_ / "lattice.json") << R"({"degree": [3, 1],
      "end": {"offsets": [{"index": [1, 0], "delta": [12, 0]}, {"index": [1, 1], "delta": [12, 0]},
                          {"index": [2, 0], "delta": [8, 0]}, {"index": [2, 1], "delta": [8, 0]}]}})";
  }
  Result run(const std::string& args) const { return CliTest::run("morph " + args); }
};

TEST_F(Morph, WritesTheInBetweensFromAToBAndAContactSheet) {
  const Result r = run("a.exr b.exr --lattice lattice.json --frames 5 --out out --threads 2");
  ASSERT_EQ(r.code, 0) << r.err;
  for (int f = 0; f < 5; ++f) EXPECT_TRUE(fs::exists(dir_ / "out" / ("morph.000" + std::to_string(f) + ".exr"))) << f;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "contact_sheet.png"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "morph.0005.exr"));
  const Exr a = read(dir_ / "a.exr"), b = read(dir_ / "b.exr");
  const Exr first = read(dir_ / "out" / "morph.0000.exr"), last = read(dir_ / "out" / "morph.0004.exr");
  ASSERT_EQ(first.channels, (std::vector<std::string>{"R", "G", "B", "A"}));
  ASSERT_EQ(first.width, 32);
  ASSERT_EQ(first.height, 18);
  EXPECT_EQ(first.pixels, a.pixels);  // t = 0 is A
  // t = 1 is B (which has no alpha: it gets A = 1).
  ASSERT_EQ(last.pixels.size(), 32u * 18u * 4u);
  for (std::size_t p = 0; p < 32u * 18u; ++p) {
    for (std::size_t c = 0; c < 3; ++c) ASSERT_EQ(last.pixels[p * 4 + c], b.pixels[p * 3 + c]) << p;
    ASSERT_EQ(last.pixels[p * 4 + 3], 1.0f);
  }
  // Halfway: every pixel covered (alpha 1), and the warp is not the plain cross-dissolve.
  const Exr mid = read(dir_ / "out" / "morph.0002.exr");
  double diff = 0.0;
  for (std::size_t p = 0; p < 32u * 18u; ++p) {
    ASSERT_EQ(mid.pixels[p * 4 + 3], 1.0f) << p;
    diff += std::abs(mid.pixels[p * 4] - 0.5 * (a.pixels[p * 4] + b.pixels[p * 3]));
  }
  EXPECT_GT(diff, 5.0);
}

TEST_F(Morph, ResultsDoNotDependOnTheThreadCount) {
  std::ofstream(dir_ / "curved.json") << R"({"start": {"offsets": [{"index": [1, 1], "delta": [3, 2]}]},
                                             "end": {"offsets": [{"index": [2, 1], "delta": [-4, 1]}, {"index": [1, 2], "delta": [2, -3]}]}})";
  ASSERT_EQ(run("a.exr b.exr --lattice curved.json --frames 3 --out one --threads 1 --no-contact-sheet --ease sine").code, 0);
  ASSERT_EQ(run("a.exr b.exr --lattice curved.json --frames 3 --out two --threads 2 --no-contact-sheet --ease sine").code, 0);
  EXPECT_FALSE(fs::exists(dir_ / "one" / "contact_sheet.png"));
  for (const char* f : {"morph.0000.exr", "morph.0001.exr", "morph.0002.exr"}) {
    const Exr x = read(dir_ / "one" / f), y = read(dir_ / "two" / f);
    ASSERT_FALSE(x.pixels.empty());
    EXPECT_EQ(x.pixels, y.pixels) << f;
  }
}

TEST_F(Morph, ImagesOfDifferentSizesAreRefused) {
  write_image(dir_ / "small.exr", 16, 18, 2, 0.5f, 0.5f, true);
  const Result r = run("a.exr small.exr --lattice lattice.json --out out");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("small.exr"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("same size"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(Morph, BadLatticeIsOneMessageWithTheJsonPointer) {
  std::ofstream(dir_ / "bad.json") << R"({"end": {"offsets": [{"index": [9, 0], "delta": [1, 1]}]}})";
  const Result r = run("a.exr b.exr --lattice bad.json --out out");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.json: /end/offsets/0/index/0: expected an integer in [0, 3]"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(Morph, BadOptionsAndFilesExitWithTwo) {
  EXPECT_EQ(run("a.exr b.exr --lattice lattice.json --frames 1 --out out").code, 2);
  const Result name = run("a.exr b.exr --lattice lattice.json --name frame.png --out out");
  EXPECT_EQ(name.code, 2);
  EXPECT_NE(name.err.find("--name"), std::string::npos) << name.err;
  EXPECT_EQ(run("a.exr missing.exr --lattice lattice.json --out out").code, 2);
  EXPECT_EQ(run("a.exr b.exr --out out").code, 2);  // --lattice is required
  std::ofstream(dir_ / "junk.exr") << "not an image";
  const Result junk = run("a.exr junk.exr --lattice lattice.json --out out");
  EXPECT_EQ(junk.code, 2);
  EXPECT_NE(junk.err.find("junk.exr"), std::string::npos) << junk.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

}  // namespace
