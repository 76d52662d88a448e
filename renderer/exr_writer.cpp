#include "renderer/exr_writer.h"

#include "renderer/atomic_file.h"
#include "renderer/error.h"

#include <Imath/half.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfRgbaFile.h>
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
  std::vector<Imf::Rgba> pixels(image.pixels.size());
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const glm::vec4& p = image.pixels[i];
    pixels[i] = Imf::Rgba(to_half(p.r), to_half(p.g), to_half(p.b), to_half(p.a));
  }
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

  write_atomically(path, [&](const std::filesystem::path& tmp) {
    try {
      Imf::RgbaOutputFile file(tmp.c_str(), header, Imf::WRITE_RGBA);
      file.setFrameBuffer(pixels.data(), 1, static_cast<std::size_t>(image.width));
      file.writePixels(image.height);
    } catch (const std::exception& e) {
      throw Error(path.string() + ": cannot write EXR: " + e.what());
    }
  });
}

}  // namespace renderer
