// Frame checksums: the documented canonical stream, independence of EXR layout and metadata,
// sensitivity to one pixel, differences; the tile-size and write-failure guarantees they rest on.
#include "renderer/frame_checksum.h"

#include "animation/camera_rig.h"
#include "renderer/atomic_file.h"
#include "renderer/camera.h"
#include "renderer/error.h"
#include "renderer/exr_writer.h"
#include "renderer/integrator.h"
#include "renderer/ray_scene.h"
#include "renderer/sha256.h"
#include "scenes/builtin_scenes.h"
#include "scenes/shot.h"

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfTiledOutputFile.h>
#include "tests/scratch.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

namespace renderer {
namespace {

namespace fs = std::filesystem;

using test_support::fresh_dir;

// A small image with a gradient in RGBA and a depth AOV with +inf where "nothing was hit".
Image test_image(int w, int h) {
  Image img(w, h);
  img.depth.assign(img.pixels.size(), 0.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      img.at(x, y) = {0.01f * static_cast<float>(x), 0.02f * static_cast<float>(y), 0.5f, x % 3 == 0 ? 1.0f : 0.25f};
      img.depth[static_cast<std::size_t>(y * w + x)] =
          (x + y) % 5 == 0 ? std::numeric_limits<float>::infinity() : 1.5f + static_cast<float>(x);
    }
  return img;
}

// Rewrites `p` as a tiled, PIZ-compressed file with other attributes (or, with `poke`, one pixel
// of R changed).
void rewrite_tiled(const FramePixels& p, const fs::path& path, bool poke) {
  const Imath::Box2i dw(Imath::V2i(p.min_x, p.min_y), Imath::V2i(p.min_x + p.width - 1, p.min_y + p.height - 1));
  Imf::Header header(dw, dw);
  header.compression() = Imf::PIZ_COMPRESSION;
  header.setTileDescription(Imf::TileDescription(8, 8, Imf::ONE_LEVEL));
  header.insert("host", Imf::StringAttribute("another-machine"));
  header.insert("capDate", Imf::StringAttribute("2031:01:01 00:00:00"));
  std::vector<FrameChannel> copy = p.channels;
  std::vector<std::vector<std::uint16_t>> halves(copy.size());
  Imf::FrameBuffer fb;
  for (std::size_t k = 0; k < copy.size(); ++k) {
    FrameChannel& c = copy[k];
    if (poke && c.name == "R") c.bits[7] ^= 1u;  // flip the lowest mantissa bit of one pixel
    const Imf::PixelType type = c.type == ChannelType::kHalf ? Imf::HALF : c.type == ChannelType::kFloat ? Imf::FLOAT : Imf::UINT;
    header.channels().insert(c.name, Imf::Channel(type));
    if (c.type == ChannelType::kHalf) {
      halves[k].assign(c.bits.begin(), c.bits.end());
      fb.insert(c.name, Imf::Slice::Make(type, halves[k].data(), dw, 2, 2 * static_cast<std::size_t>(p.width)));
    } else {
      fb.insert(c.name, Imf::Slice::Make(type, c.bits.data(), dw, 4, 4 * static_cast<std::size_t>(p.width)));
    }
  }
  Imf::TiledOutputFile file(path.c_str(), header);
  file.setFrameBuffer(fb);
  file.writeTiles(0, file.numXTiles() - 1, 0, file.numYTiles() - 1);
}

void put_u32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s += static_cast<char>((v >> (8 * i)) & 0xffu);
}

}  // namespace

// The byte stream documented in frame_checksum.h, built here by hand from the file's pixels.
TEST(FrameChecksum, IsTheSha256OfTheDocumentedByteStream) {
  const fs::path d = fresh_dir("ck_stream");
  write_exr(d / "f.exr", test_image(5, 3), {});
  const FramePixels p = read_frame_pixels(d / "f.exr");
  ASSERT_EQ(p.channels.size(), 5u);
  EXPECT_EQ(p.channels[0].name, "A");
  EXPECT_EQ(p.channels[4].name, "Z");
  std::string s = "flythrough-frame-checksum";
  put_u32(s, 1);
  put_u32(s, 0);
  put_u32(s, 0);
  put_u32(s, 5);
  put_u32(s, 3);
  put_u32(s, 5);
  for (const char* name : {"A", "B", "G", "R", "Z"}) {
    put_u32(s, 1);
    s += name;
    put_u32(s, std::string(name) == "Z" ? 2u : 1u);
  }
  for (const FrameChannel& c : p.channels)
    for (const std::uint32_t b : c.bits) {
      s += static_cast<char>(b & 0xffu);
      s += static_cast<char>((b >> 8) & 0xffu);
      if (c.type != ChannelType::kHalf) {
        s += static_cast<char>((b >> 16) & 0xffu);
        s += static_cast<char>((b >> 24) & 0xffu);
      }
    }
  EXPECT_EQ(frame_checksum(p), sha256_hex(s));
  EXPECT_EQ(file_checksum(d / "f.exr"), sha256_hex(s));
  // The pixel values read back are the written ones (half-rounded); +inf depth survives.
  const FrameChannel* z = p.find("Z");
  ASSERT_NE(z, nullptr);
  EXPECT_TRUE(std::isinf(z->value(0)));
  EXPECT_EQ(z->value(1), 2.5);
  EXPECT_EQ(p.find("B")->value(4), 0.5);
  fs::remove_all(d);
}

TEST(FrameChecksum, IgnoresCompressionTilingAndAttributesButNotOnePixel) {
  const fs::path d = fresh_dir("ck_layout");
  write_exr(d / "scan.exr", test_image(37, 21), {.fps = 24.0, .frame = 3});
  write_exr(d / "meta.exr", test_image(37, 21), {.fps = 30.0, .frame = 99});  // other attributes
  const FramePixels p = read_frame_pixels(d / "scan.exr");
  rewrite_tiled(p, d / "tiled.exr", false);
  rewrite_tiled(p, d / "poked.exr", true);
  const std::string sum = file_checksum(d / "scan.exr");
  EXPECT_EQ(sum.size(), 64u);
  EXPECT_EQ(file_checksum(d / "meta.exr"), sum);
  EXPECT_EQ(file_checksum(d / "tiled.exr"), sum);
  EXPECT_NE(fs::file_size(d / "tiled.exr"), fs::file_size(d / "scan.exr"));  // really another layout
  EXPECT_NE(file_checksum(d / "poked.exr"), sum);

  // The difference names that pixel and channel.
  const FramePixels q = read_frame_pixels(d / "poked.exr");
  const FrameDifference diff = compare_frames(p, q);
  ASSERT_TRUE(diff.comparable);
  EXPECT_EQ(diff.differing, 1u);
  EXPECT_EQ(diff.max_channel, "R");
  EXPECT_EQ(diff.max_x, 7);
  EXPECT_EQ(diff.max_y, 0);
  EXPECT_GT(diff.max_abs, 0.0);
  EXPECT_LT(diff.max_abs, 1e-3);
  EXPECT_TRUE(std::isfinite(diff.psnr_db));
  EXPECT_GT(diff.psnr_db, 60.0);
  const FrameDifference same = compare_frames(p, p);
  EXPECT_EQ(same.differing, 0u);
  EXPECT_EQ(same.max_abs, 0.0);
  EXPECT_TRUE(std::isinf(same.psnr_db));

  // The difference image holds |b - a| per channel.
  write_difference_exr(d / "diff.exr", p, q);
  const FramePixels dp = read_frame_pixels(d / "diff.exr");
  ASSERT_NE(dp.find("R"), nullptr);
  EXPECT_EQ(dp.find("R")->type, ChannelType::kFloat);
  EXPECT_EQ(dp.find("R")->value(7), diff.max_abs);
  EXPECT_EQ(dp.find("R")->value(6), 0.0);
  EXPECT_EQ(dp.find("G")->value(7), 0.0);
  // A NaN or an infinity against a number is marked with the largest finite float, not inf.
  FramePixels r = q;
  for (FrameChannel& c : r.channels) {
    if (c.name != "G") continue;
    c.bits[3] = 0x7c00u;  // HALF +inf
    c.bits[5] = 0x7e00u;  // HALF NaN
  }
  write_difference_exr(d / "diff2.exr", p, r);
  const FramePixels dr = read_frame_pixels(d / "diff2.exr");
  EXPECT_EQ(dr.find("G")->value(3), static_cast<double>(kDifferenceMarker));
  EXPECT_EQ(dr.find("G")->value(5), static_cast<double>(kDifferenceMarker));
  fs::remove_all(d);
}

TEST(FrameChecksum, UnreadableFilesAreErrorsNamingTheFile) {
  const fs::path d = fresh_dir("ck_bad");
  write_exr(d / "good.exr", test_image(16, 16), {});
  // Truncated copy.
  const auto size = fs::file_size(d / "good.exr");
  fs::copy_file(d / "good.exr", d / "cut.exr");
  fs::resize_file(d / "cut.exr", size / 2);
  std::ofstream(d / "text.exr") << "not an image";
  for (const char* name : {"cut.exr", "text.exr", "missing.exr"}) {
    try {
      file_checksum(d / name);
      ADD_FAILURE() << name << " did not throw";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  fs::remove_all(d);
}

// Pixels do not depend on the tile size (tile order and work split), for the integrators that
// trace batches per tile, also for image sizes that leave partial tiles and partial quads.
TEST(Integrator, FramesAreBitIdenticalForAnyTileSize) {
  const scenes::Shot shot = scenes::default_shot();
  const SceneDesc desc = scenes::builtin_scene(shot.scene.builtin);
  const RayScene scene(desc);
  const animation::CameraRig rig(shot.camera);
  const animation::Pose pose = rig.pose(shot.frame_time(40));
  for (const auto& [w, h] : {std::pair{64, 36}, std::pair{30, 18}}) {
    const Camera cam(pose.position, pose.orientation, pose.fov_y_rad, w, h);
    for (const Integrator integrator : {Integrator::kPreview, Integrator::kDirect, Integrator::kPath}) {
      RenderSettings s{.integrator = integrator, .spp = 2, .frame = 40, .max_bounces = 3};
      s.aovs = {.depth = true, .normal = true};
      const Image ref = render_frame(scene, cam, s);
      for (const int tile : {4, 8, 12, 32, 64}) {
        s.tile_size = tile;
        const Image img = render_frame(scene, cam, s);
        ASSERT_EQ(img.pixels.size(), ref.pixels.size());
        EXPECT_EQ(std::memcmp(img.pixels.data(), ref.pixels.data(), ref.pixels.size() * sizeof(glm::vec4)), 0)
            << w << "x" << h << " tile " << tile << " integrator " << static_cast<int>(integrator);
        EXPECT_EQ(std::memcmp(img.depth.data(), ref.depth.data(), ref.depth.size() * sizeof(float)), 0);
        EXPECT_EQ(std::memcmp(img.normal.data(), ref.normal.data(), ref.normal.size() * sizeof(glm::vec3)), 0);
      }
    }
  }
  RenderSettings bad{};
  for (const int tile : {0, 6, 260}) {
    bad.tile_size = tile;
    EXPECT_THROW(render_frame(scene, Camera({0, 2, 0}, glm::dquat(1, 0, 0, 0), 0.6, 8, 8), bad), Error);
  }
}

}  // namespace renderer
