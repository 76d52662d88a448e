#include "renderer/exr_writer.h"

#include "renderer/atomic_file.h"
#include "renderer/camera.h"
#include "renderer/error.h"

#include <OpenImageIO/imageio.h>
#include "tests/scratch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>

namespace renderer {
namespace {

namespace fs = std::filesystem;

using test_support::file_count;
using test_support::fresh_dir;

TEST(ExrWriter, WritesRgbaHalfZipWithStandardAttributes) {
  const fs::path dir = fresh_dir("exr");
  Image img(13, 7);
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 13; ++x) img.at(x, y) = glm::vec4(x * 0.1f, y * 0.2f, 0.5f, 1.0f);
  const Camera cam({1, 2, 3}, glm::dquat(1, 0, 0, 0), 0.7, 13, 7);
  write_exr(dir / "f.0001.exr", img,
            {.world_to_camera = cam.camera_from_world(), .world_to_ndc = cam.ndc_from_world(), .fps = 24.0, .frame = 1});
  EXPECT_EQ(file_count(dir), 1u);  // no temporary left behind

  auto in = OIIO::ImageInput::open((dir / "f.0001.exr").string());
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& spec = in->spec();
  EXPECT_EQ(spec.width, 13);
  EXPECT_EQ(spec.height, 7);
  ASSERT_EQ(spec.nchannels, 4);
  EXPECT_EQ(spec.channelnames[3], "A");
  EXPECT_EQ(spec.format, OIIO::TypeDesc::HALF);
  EXPECT_EQ(spec.get_string_attribute("compression"), "piz");
  const OIIO::ParamValue* w2c = spec.find_attribute("worldToCamera");
  ASSERT_NE(w2c, nullptr);
  ASSERT_EQ(w2c->type(), OIIO::TypeMatrix44);
  EXPECT_NE(spec.find_attribute("worldToNDC"), nullptr);
  EXPECT_EQ(spec.get_int_attribute("flythrough:frame"), 1);
  const OIIO::ParamValue* fps = spec.find_attribute("framesPerSecond");
  ASSERT_NE(fps, nullptr);
  ASSERT_EQ(fps->type(), OIIO::TypeRational);
  EXPECT_EQ(static_cast<const int*>(fps->data())[0], 24);
  EXPECT_EQ(static_cast<const int*>(fps->data())[1], 1);
  // worldToCamera carries the translation of the camera at (1, 2, 3): p = (1, 2, 3) maps to 0.
  const auto* m = static_cast<const float*>(w2c->data());
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(1 * m[0 * 4 + j] + 2 * m[1 * 4 + j] + 3 * m[2 * 4 + j] + m[3 * 4 + j], 0.0f, 1e-5f);
  std::vector<float> px(13 * 7 * 4);
  ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, px.data()));
  EXPECT_NEAR(px[(3 * 13 + 5) * 4 + 0], 0.5f, 1e-3f);
  EXPECT_NEAR(px[(3 * 13 + 5) * 4 + 1], 0.6f, 1e-3f);
  fs::remove_all(dir);
}

TEST(ExrWriter, AovsGoIntoTheSameFileWithCompositorNames) {
  const fs::path dir = fresh_dir("exr_aov");
  Image img(5, 3);
  img.depth.assign(15, 2.5f);
  img.depth[0] = std::numeric_limits<float>::infinity();
  img.normal.assign(15, glm::vec3(0, 1, 0));
  img.albedo.assign(15, glm::vec3(0.25f, 0.5f, 0.75f));
  img.object_id.assign(15, 7.0f);
  img.material_id.assign(15, 3.0f);
  write_exr(dir / "a.exr", img, {});
  auto in = OIIO::ImageInput::open((dir / "a.exr").string());
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& spec = in->spec();
  std::map<std::string, OIIO::TypeDesc> channels;
  for (int c = 0; c < spec.nchannels; ++c) channels[spec.channelnames[static_cast<std::size_t>(c)]] = spec.channelformat(c);
  for (const char* n : {"R", "G", "B", "A", "N.X", "N.Y", "N.Z", "albedo.R", "albedo.G", "albedo.B"}) {
    EXPECT_EQ(channels[n], OIIO::TypeDesc::HALF) << n;
  }
  for (const char* n : {"Z", "id.object", "id.material"}) EXPECT_EQ(channels[n], OIIO::TypeDesc::FLOAT) << n;
  std::vector<float> px(static_cast<std::size_t>(15 * spec.nchannels));
  ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data()));
  const int z = spec.channelindex("Z"), id = spec.channelindex("id.object"), ny = spec.channelindex("N.Y");
  EXPECT_TRUE(std::isinf(px[static_cast<std::size_t>(z)]));
  EXPECT_EQ(px[static_cast<std::size_t>(spec.nchannels + z)], 2.5f);
  EXPECT_EQ(px[static_cast<std::size_t>(spec.nchannels + id)], 7.0f);
  EXPECT_EQ(px[static_cast<std::size_t>(ny)], 1.0f);
  fs::remove_all(dir);
}

TEST(ExrWriter, ChecksumOfTheConvertedPixelsEqualsTheFileReadBack) {
  // The render loop checksums exr_pixels() instead of re-reading the file: the bits must be the
  // ones the file holds, for every channel type and awkward value (NaN, inf, -0, beyond half,
  // subnormal), with and without AOVs.
  const fs::path dir = fresh_dir("exr_sum");
  Image img(37, 11);
  const float odd[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), -0.0f, 1e6f, -1e6f, 3e-8f,
                       0.1f, 65504.0f, 1.0f / 3.0f};
  for (std::size_t i = 0; i < img.pixels.size(); ++i) {
    for (int c = 0; c < 4; ++c) img.pixels[i][c] = odd[(i + static_cast<std::size_t>(c)) % 9] * (i % 2 ? 1.0f : 0.37f);
  }
  write_exr(dir / "plain.exr", img, {});
  EXPECT_EQ(frame_checksum(exr_pixels(img)), file_checksum(dir / "plain.exr"));
  img.depth.assign(img.pixels.size(), 0.0f);
  img.normal.assign(img.pixels.size(), glm::vec3(0.0f));
  img.albedo.assign(img.pixels.size(), glm::vec3(0.5f));
  img.object_id.assign(img.pixels.size(), 0.0f);
  img.material_id.assign(img.pixels.size(), 0.0f);
  for (std::size_t i = 0; i < img.pixels.size(); ++i) {
    img.depth[i] = odd[i % 9];
    img.normal[i] = glm::vec3(odd[(i + 1) % 9], odd[(i + 2) % 9], -odd[i % 9]);
    img.object_id[i] = static_cast<float>(i);
    img.material_id[i] = odd[(i + 4) % 9];
  }
  write_exr(dir / "aovs.exr", img, {.fps = 30.0, .frame = 4});
  const FramePixels p = exr_pixels(img);
  EXPECT_EQ(p.channels.size(), 13u);
  EXPECT_EQ(frame_checksum(p), file_checksum(dir / "aovs.exr"));
  EXPECT_NE(frame_checksum(p), file_checksum(dir / "plain.exr"));
  fs::remove_all(dir);
}

TEST(ExrWriter, UnwritableDirectoryThrowsAndLeavesNothing) {
  const fs::path dir = fresh_dir("exr_missing");
  Image img(4, 4);
  EXPECT_THROW(write_exr(dir / "no" / "such" / "f.exr", img, {}), Error);
  EXPECT_EQ(file_count(dir), 0u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace renderer
