// End-to-end: `flythrough export` keeps the look of the built-in city, whose window facades and
// lane lines are procedural materials (baked to textures by the writer). A frame of the default
// shot is compared with the same frame rendered from the exported file through its camera.
#include "tests/app/cli_support.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using cli_support::Result;

class ExportLook : public cli_support::CliTest {
 protected:
  ExportLook() : CliTest("export_look") {}
};

// An image's R, G and B channels, row-major.
struct Rgb {
  int width = 0, height = 0;
  std::vector<float> px;
};

Rgb read_rgb(const fs::path& p) {
  Rgb img;
  auto in = OIIO::ImageInput::open(p.string());
  if (!in) {
    ADD_FAILURE() << p << ": " << OIIO::geterror();
    return img;
  }
  const OIIO::ImageSpec spec = in->spec();
  std::vector<float> all(static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height) * static_cast<std::size_t>(spec.nchannels));
  EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, all.data())) << in->geterror();
  const int channel[3] = {spec.channelindex("R"), spec.channelindex("G"), spec.channelindex("B")};
  EXPECT_TRUE(channel[0] >= 0 && channel[1] >= 0 && channel[2] >= 0) << p;
  if (channel[0] < 0 || channel[1] < 0 || channel[2] < 0) return img;
  img.width = spec.width;
  img.height = spec.height;
  for (std::size_t i = 0; i < all.size(); i += static_cast<std::size_t>(spec.nchannels)) {
    for (int c : channel) img.px.push_back(all[i + static_cast<std::size_t>(c)]);
  }
  return img;
}

// The means over k x k pixel blocks (width and height multiples of k).
Rgb block_means(const Rgb& a, int k) {
  Rgb out{a.width / k, a.height / k, {}};
  out.px.assign(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height) * 3, 0.0f);
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      for (int c = 0; c < 3; ++c) {
        out.px[(static_cast<std::size_t>(y / k) * static_cast<std::size_t>(out.width) + static_cast<std::size_t>(x / k)) * 3 + static_cast<std::size_t>(c)] +=
            a.px[(static_cast<std::size_t>(y) * static_cast<std::size_t>(a.width) + static_cast<std::size_t>(x)) * 3 + static_cast<std::size_t>(c)] /
            static_cast<float>(k * k);
      }
    }
  }
  return out;
}

// Peak signal-to-noise ratio over R, G and B in dB, for a peak of 1 (albedos lie in [0, 1]).
double psnr(const Rgb& a, const Rgb& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.px.size(); ++i) sum += (static_cast<double>(a.px[i]) - b.px[i]) * (static_cast<double>(a.px[i]) - b.px[i]);
  const double mse = sum / static_cast<double>(a.px.size());
  return mse > 0.0 ? -10.0 * std::log10(mse) : 1e9;
}

// Frame 48 of the default shot (t = 2 s at its 24 fps): a facade close by, lane lines, the
// plaza. Rendered from the exported file at the same frame number, so that both renders jitter
// their camera samples alike. The sky is not exported: the shot gives the city's. Measured:
// 32.1 dB per pixel (39.9 dB over 4 x 4 blocks); without the bake (base colours only) 17.4 dB.
TEST_F(ExportLook, TheExportedCityRendersLikeTheBuiltInOne) {
  const std::string settings = " --frames 48 --resolution 320x180 --spp 1 --integrator preview -q --no-contact-sheet";
  Result r = run("render --out builtin" + settings);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("export --time 2 --out city.glb");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ofstream(dir_ / "exported.json") << R"({
  "scene": {"gltf": "city.glb", "use_camera": "shot_camera",
            "sky": {"zenith": [0.22, 0.42, 0.85], "horizon": [0.78, 0.84, 0.92], "ground": [0.3, 0.28, 0.26]}},
  "camera": {"timing": {"duration": 4}},
  "output": {"fps": 24}
})";
  r = run("render exported.json --out exported" + settings);
  ASSERT_EQ(r.code, 0) << r.err;

  const Rgb a = read_rgb(dir_ / "builtin" / "frame.0048.exr"), b = read_rgb(dir_ / "exported" / "frame.0048.exr");
  ASSERT_EQ(a.width, 320);
  ASSERT_EQ(a.height, 180);
  ASSERT_EQ(b.width, a.width);
  ASSERT_EQ(b.height, a.height);
  // Procedural patterns are filtered over the pixel's footprint as the baked textures are
  // MIP-filtered (shading.cpp), so the two agree pixel by pixel up to the filters' shapes.
  const double per_pixel = psnr(a, b), blocks = psnr(block_means(a, 4), block_means(b, 4));
  std::printf("PSNR of the exported city: %.2f dB per pixel, %.2f dB over 4 x 4 blocks\n", per_pixel, blocks);
  EXPECT_GE(per_pixel, 30.0);
  EXPECT_GE(blocks, 35.0);
}

}  // namespace
