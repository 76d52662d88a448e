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

#include <cmath>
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

void write_exr(const std::filesystem::path& path, const Image& image, const ExrMetadata& meta) {
  if (image.width <= 0 || image.height <= 0) throw Error(path.string() + ": cannot write an empty image");
  const std::size_t n = image.pixels.size();
  const auto w = static_cast<std::size_t>(image.width);
  auto check = [&](std::size_t size, const char* what) {
    if (size != 0 && size != n) throw Error(path.string() + std::string(": AOV '") + what + "' has the wrong size");
  };
  check(image.depth.size(), "depth");
  check(image.normal.size(), "normal");
  check(image.albedo.size(), "albedo");
  check(image.object_id.size(), "id");
  check(image.material_id.size(), "id");

  Imf::Header header(image.width, image.height);
  header.compression() = Imf::ZIP_COMPRESSION;
  header.zipCompressionLevel() = 4;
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

  // Channel data, converted once: colour-like channels as half, depth and ids as float.
  Imf::FrameBuffer fb;
  std::vector<half> rgba(4 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 4; ++c) rgba[4 * i + static_cast<std::size_t>(c)] = to_half(image.pixels[i][c]);
  const char* rgba_names[] = {"R", "G", "B", "A"};
  for (int c = 0; c < 4; ++c) {
    header.channels().insert(rgba_names[c], Imf::Channel(Imf::HALF));
    fb.insert(rgba_names[c], Imf::Slice(Imf::HALF, reinterpret_cast<char*>(rgba.data() + c), 4 * sizeof(half), 4 * sizeof(half) * w));
  }
  auto add_vec3 = [&](const std::vector<glm::vec3>& src, std::vector<half>& dst, const char* const names[3]) {
    if (src.empty()) return;
    dst.resize(3 * n);
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) dst[3 * i + static_cast<std::size_t>(c)] = to_half(src[i][c]);
    for (int c = 0; c < 3; ++c) {
      header.channels().insert(names[c], Imf::Channel(Imf::HALF));
      fb.insert(names[c], Imf::Slice(Imf::HALF, reinterpret_cast<char*>(dst.data() + c), 3 * sizeof(half), 3 * sizeof(half) * w));
    }
  };
  auto add_float = [&](const std::vector<float>& src, const char* name) {
    if (src.empty()) return;
    header.channels().insert(name, Imf::Channel(Imf::FLOAT));
    fb.insert(name, Imf::Slice(Imf::FLOAT, const_cast<char*>(reinterpret_cast<const char*>(src.data())), sizeof(float), sizeof(float) * w));
  };
  std::vector<half> normal, albedo;
  static const char* const kNormal[3] = {"N.X", "N.Y", "N.Z"};
  static const char* const kAlbedo[3] = {"albedo.R", "albedo.G", "albedo.B"};
  add_float(image.depth, "Z");
  add_vec3(image.normal, normal, kNormal);
  add_vec3(image.albedo, albedo, kAlbedo);
  add_float(image.object_id, "id.object");
  add_float(image.material_id, "id.material");

  write_exr_file(path, header, fb, image.height);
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
