// renderer/exr_writer.h: writes a frame as OpenEXR through the OpenEXR library.
//
//   renderer::ExrMetadata meta{.world_to_camera = cam.camera_from_world(),
//                              .world_to_ndc = cam.ndc_from_world(), .fps = 24.0};
//   renderer::write_exr("out/frame.0001.exr", image, meta);   // throws renderer::Error
//
// Format: scanline, PIZ compression (lossless wavelet + Huffman, made for grainy images: on a
// 1080p path-traced frame 2.3x less CPU than ZIP level 4 for a file 2% larger, which keeps
// output off the render's cores), display window = data window = the image.
// Channels: R G B A (HALF) and, for the AOVs the image carries, Z (FLOAT; +inf where nothing
// was hit), N.X N.Y N.Z (HALF, world space), albedo.R albedo.G albedo.B (HALF), id.object and
// id.material (FLOAT; 0 = background) — the names Nuke, Blender and OpenImageIO tools expect. Standard attributes: worldToCamera (converted to OpenEXR's left-handed, +z forward
// camera space by negating camera z), worldToNDC, framesPerSecond (as a rational). Pixel values
// in HALF channels that are NaN or infinite are written as 0 / the largest half (none occur in
// our renders); FLOAT channels are written as they are (Z is +inf where nothing was hit).
// The file is written atomically (see atomic_file.h).
//
// exr_pixels() is the conversion alone: the channels, types and raw bits write_exr stores, in
// OpenEXR's channel order. PIZ is lossless, so reading the file back gives exactly these bits:
// frame_checksum(exr_pixels(image)) equals file_checksum of the written file, without reading
// it back (tested).
#pragma once

#include "renderer/frame_checksum.h"
#include "renderer/image.h"

#include <glm/mat4x4.hpp>

#include <filesystem>

namespace renderer {

struct ExrMetadata {
  glm::dmat4 world_to_camera{1.0};  // our camera space (-z forward), column vectors
  glm::dmat4 world_to_ndc{1.0};     // Camera::ndc_from_world(), column vectors
  double fps = 24.0;
  int frame = 0;                    // written as the int attribute "flythrough:frame"
};

// Throws renderer::Error for an empty image or an AOV of the wrong size.
FramePixels exr_pixels(const Image& image);
// write_exr(path, exr_pixels(image), meta).
void write_exr(const std::filesystem::path& path, const Image& image, const ExrMetadata& meta);
// Writes the channels of `pixels` (HALF, FLOAT or UINT, data window at the origin) as they are.
void write_exr(const std::filesystem::path& path, const FramePixels& pixels, const ExrMetadata& meta);

// Threads OpenEXR may use to compress a file's line blocks in parallel (OpenEXR's global
// pool; 0: compress on the calling thread). The bytes written do not depend on it.
void set_exr_threads(int threads);

// The matrices as OpenEXR stores them (row vectors, p' = p M), exposed for tests:
// element [i][j] of the returned array is M[i][j].
using RowMatrix = float[4][4];
void exr_world_to_camera(const glm::dmat4& world_to_camera, RowMatrix out);
void exr_world_to_ndc(const glm::dmat4& world_to_ndc, RowMatrix out);

}  // namespace renderer
