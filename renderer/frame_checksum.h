// renderer/frame_checksum.h: canonical frame checksums, and pixel differences between frames.
//
//   renderer::FramePixels a = renderer::read_frame_pixels("out/frame.0001.exr");
//   std::string sum = renderer::frame_checksum(a);            // 64 hex digits (SHA-256)
//   renderer::FrameDifference d = renderer::compare_frames(a, b);
//
// The checksum depends on the image size, the channel names and types and the raw pixel values
// only — never on compression, scanline/tile layout, line order or any attribute (timestamps,
// host, camera matrices). It is the SHA-256 of this byte stream (all integers little-endian):
//   "flythrough-frame-checksum" (25 ASCII bytes, no terminator), u32 version = 1,
//   i32 data-window min x, i32 min y, u32 width, u32 height, u32 channel count C,
//   C times: u32 name length in bytes, the name (UTF-8, no terminator), u32 type
//            (OpenEXR's PixelType: 0 UINT, 1 HALF, 2 FLOAT),
//   then channel after channel (in that same order), every pixel of the data window row by row
//   from the top, left to right, as its raw bit pattern: 2 bytes for HALF, 4 for FLOAT and UINT.
// Channels are in OpenEXR's order (sorted by name, byte-wise). Raw bits mean that -0 and +0,
// or two NaN payloads, are different values.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace renderer {

enum class ChannelType : std::uint32_t { kUint = 0, kHalf = 1, kFloat = 2 };  // OpenEXR numbering

struct FrameChannel {
  std::string name;
  ChannelType type = ChannelType::kHalf;
  std::vector<std::uint32_t> bits;  // raw bit pattern per pixel (HALF in the low 16 bits), row-major
  // The value of pixel i as a double (HALF and FLOAT converted exactly, UINT as an integer).
  double value(std::size_t i) const;
};

// The pixels of one single-part EXR image (scanline or tiled; every channel full resolution).
struct FramePixels {
  int min_x = 0, min_y = 0;  // data window origin
  int width = 0, height = 0;
  std::vector<FrameChannel> channels;  // sorted by name
  const FrameChannel* find(const std::string& name) const;
};

// Reads every channel of an EXR file. Throws renderer::Error (naming the file) when it cannot be
// opened or decoded (truncated, not EXR), is deep or multi-part, or has subsampled channels.
FramePixels read_frame_pixels(const std::filesystem::path& exr);

// SHA-256 of the canonical byte stream above, as 64 lower-case hex digits.
std::string frame_checksum(const FramePixels& pixels);
// read_frame_pixels + frame_checksum.
std::string file_checksum(const std::filesystem::path& exr);

// b - a, channel by channel (a channel present in only one image is reported, not compared).
struct FrameDifference {
  bool comparable = false;    // false: sizes differ (see `why`)
  std::string why;            // why not comparable, or the channels present in one image only
  double max_abs = 0.0;       // largest |b - a| over all common channels (inf: a non-finite
                              // value against a different one; equal bit patterns count 0)
  std::string max_channel;    // the channel where max_abs occurs
  int max_x = 0, max_y = 0;   // and the pixel (data-window coordinates)
  double psnr_db = 0.0;       // over R, G, B, A with peak 1 (over all channels when the image
                              // has no RGBA); +inf when those values are identical; pairs with a
                              // non-finite value are left out
  std::size_t differing = 0;  // number of (pixel, channel) values whose bits differ
};
FrameDifference compare_frames(const FramePixels& a, const FramePixels& b);

// The difference image's value where |b - a| is not a finite float (one side NaN or infinite,
// or the difference overflows): the largest finite float, so the image stays finite.
inline constexpr float kDifferenceMarker = 3.40282347e38f;

// Writes |b - a| of every common channel as FLOAT channels of the same names (ZIP, scanline),
// atomically; kDifferenceMarker where that is not finite. Requires comparable frames (throws
// renderer::Error otherwise, or on write errors).
void write_difference_exr(const std::filesystem::path& path, const FramePixels& a, const FramePixels& b);

}  // namespace renderer
