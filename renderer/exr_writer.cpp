#include "renderer/exr_writer.h"

#include "renderer/atomic_file.h"
#include "renderer/error.h"
#include "renderer/exr_file.h"

#include <Imath/half.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfThreading.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace renderer {
namespace {

// Column-vector glm matrix A (p' = A p) -> row-vector matrix M = A^T; glm's m[c][r] = A[r][c]
// = M[c][r], so the indices carry over unchanged.
void to_rows(const glm::dmat4& a, RowMatrix out) {
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) out[i][j] = static_cast<float>(a[i][j]);
}

Imath::M44f to_imath(const RowMatrix m) {
  return Imath::M44f(m[0][0], m[0][1], m[0][2], m[0][3], m[1][0], m[1][1], m[1][2], m[1][3], m[2][0], m[2][1],
                     m[2][2], m[2][3], m[3][0], m[3][1], m[3][2], m[3][3]);
}

half to_half(float v) {
  if (std::isnan(v)) return half(0.0f);
  constexpr float kMax = 65504.0f;
  return half(std::clamp(v, -kMax, kMax));
}

}  // namespace

void exr_world_to_camera(const glm::dmat4& world_to_camera, RowMatrix out) {
  glm::dmat4 flip(1.0);
  flip[2][2] = -1.0;  // OpenEXR/RenderMan camera space: left-handed, +z forward
  to_rows(flip * world_to_camera, out);
}

void exr_world_to_ndc(const glm::dmat4& world_to_ndc, RowMatrix out) { to_rows(world_to_ndc, out); }

void set_exr_threads(int threads) { Imf::setGlobalThreadCount(std::max(threads, 0)); }

FramePixels exr_pixels(const Image& image) {
  if (image.width <= 0 || image.height <= 0) throw Error("cannot write an empty image");
  const std::size_t n = image.pixels.size();
  auto check = [&](std::size_t size, const char* what) {
    if (size != 0 && size != n) throw Error(std::string("AOV '") + what + "' has the wrong size");
  };
  check(image.depth.size(), "depth");
  check(image.normal.size(), "normal");
  check(image.albedo.size(), "albedo");
  check(image.object_id.size(), "id");
  check(image.material_id.size(), "id");
  FramePixels p;
  p.width = image.width;
  p.height = image.height;
  // Colour-like channels as half, depth and ids as float.
  auto add = [&](const char* name, ChannelType type, auto value) {
    FrameChannel c{name, type, std::vector<std::uint32_t>(n)};
    for (std::size_t i = 0; i < n; ++i) {
      c.bits[i] = type == ChannelType::kHalf ? to_half(value(i)).bits() : std::bit_cast<std::uint32_t>(value(i));
    }
    p.channels.push_back(std::move(c));
  };
  const char* rgba[] = {"R", "G", "B", "A"};
  for (int c = 0; c < 4; ++c) add(rgba[c], ChannelType::kHalf, [&](std::size_t i) { return image.pixels[i][c]; });
  auto add_vec3 = [&](const std::vector<glm::vec3>& src, const char* const names[3]) {
    if (src.empty()) return;
    for (int c = 0; c < 3; ++c) add(names[c], ChannelType::kHalf, [&](std::size_t i) { return src[i][c]; });
  };
  auto add_float = [&](const std::vector<float>& src, const char* name) {
    if (!src.empty()) add(name, ChannelType::kFloat, [&](std::size_t i) { return src[i]; });
  };
  static const char* const kNormal[3] = {"N.X", "N.Y", "N.Z"};
  static const char* const kAlbedo[3] = {"albedo.R", "albedo.G", "albedo.B"};
  add_float(image.depth, "Z");
  add_vec3(image.normal, kNormal);
  add_vec3(image.albedo, kAlbedo);
  add_float(image.object_id, "id.object");
  add_float(image.material_id, "id.material");
  // OpenEXR's order: by name, byte-wise (what read_frame_pixels returns).
  std::sort(p.channels.begin(), p.channels.end(), [](const FrameChannel& a, const FrameChannel& b) { return a.name < b.name; });
  return p;
}

void write_exr(const std::filesystem::path& path, const Image& image, const ExrMetadata& meta) {
  FramePixels pixels;
  try {
    pixels = exr_pixels(image);
  } catch (const Error& e) {
    throw Error(path.string() + ": " + e.what());
  }
  write_exr(path, pixels, meta);
}

void write_exr(const std::filesystem::path& path, const FramePixels& pixels, const ExrMetadata& meta) {
  static_assert(std::endian::native == std::endian::little, "HALF slices read the low 16 bits of each 32-bit value");
  if (pixels.width <= 0 || pixels.height <= 0) throw Error(path.string() + ": cannot write an empty image");
  Imf::Header header(pixels.width, pixels.height);
  header.compression() = Imf::PIZ_COMPRESSION;  // lossless; why PIZ: exr_writer.h
  RowMatrix w2c, w2n;
  exr_world_to_camera(meta.world_to_camera, w2c);
  exr_world_to_ndc(meta.world_to_ndc, w2n);
  Imf::addWorldToCamera(header, to_imath(w2c));
  Imf::addWorldToNDC(header, to_imath(w2n));
  // framesPerSecond as a rational: exact for integral rates, 1/1001 steps otherwise.
  const double fps = meta.fps;
  const bool integral = std::abs(fps - std::round(fps)) < 1e-9;
  Imf::Rational rate = integral ? Imf::Rational(static_cast<int>(std::lround(fps)), 1)
                                : Imf::Rational(static_cast<int>(std::lround(fps * 1001.0)), 1001);
  Imf::addFramesPerSecond(header, rate);
  header.insert("flythrough:frame", Imf::IntAttribute(meta.frame));
  // Every channel straight from its 32-bit values (a HALF channel's bits are the low 16).
  Imf::FrameBuffer fb;
  const std::size_t row = sizeof(std::uint32_t) * static_cast<std::size_t>(pixels.width);
  const std::size_t n = static_cast<std::size_t>(pixels.width) * static_cast<std::size_t>(pixels.height);
  for (const FrameChannel& c : pixels.channels) {
    if (c.bits.size() != n) throw Error(path.string() + ": channel " + c.name + " has the wrong size");
    const auto type = static_cast<Imf::PixelType>(static_cast<int>(c.type));
    header.channels().insert(c.name, Imf::Channel(type));
    fb.insert(c.name, Imf::Slice(type, const_cast<char*>(reinterpret_cast<const char*>(c.bits.data())), sizeof(std::uint32_t), row));
  }
  write_exr_file(path, header, fb, pixels.height);
}

void write_exr_file(const std::filesystem::path& path, const Imf::Header& header, const Imf::FrameBuffer& fb, int rows) {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    try {
      Imf::OutputFile file(tmp.c_str(), header);
      file.setFrameBuffer(fb);
      file.writePixels(rows);
    } catch (const std::exception& e) {
      throw Error(path.string() + ": cannot write EXR: " + e.what());
    }
  });
}

}  // namespace renderer
