#include "renderer/frame_checksum.h"

#include "renderer/error.h"
#include "renderer/exr_file.h"
#include "renderer/sha256.h"

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfTestFile.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace renderer {
namespace {

void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xffu);
}

bool is_beauty(const std::string& name) { return name == "R" || name == "G" || name == "B" || name == "A"; }

}  // namespace

double FrameChannel::value(std::size_t i) const {
  const std::uint32_t b = bits[i];
  switch (type) {
    case ChannelType::kHalf: {
      half h;
      h.setBits(static_cast<unsigned short>(b));
      return static_cast<double>(static_cast<float>(h));
    }
    case ChannelType::kFloat: {
      float f = 0.0f;
      std::memcpy(&f, &b, sizeof f);
      return static_cast<double>(f);
    }
    case ChannelType::kUint: return static_cast<double>(b);
  }
  return 0.0;
}

const FrameChannel* FramePixels::find(const std::string& name) const {
  for (const FrameChannel& c : channels)
    if (c.name == name) return &c;
  return nullptr;
}

FramePixels read_frame_pixels(const std::filesystem::path& exr) {
  bool tiled = false, deep = false, multipart = false;
  if (!Imf::isOpenExrFile(exr.c_str(), tiled, deep, multipart)) {
    std::error_code ec;
    if (!std::filesystem::exists(exr, ec)) throw Error(exr.string() + ": no such file");
    throw Error(exr.string() + ": not an OpenEXR file");
  }
  if (deep) throw Error(exr.string() + ": deep EXR images have no frame checksum");
  if (multipart) throw Error(exr.string() + ": multi-part EXR files have no frame checksum");
  FramePixels out;
  try {
    Imf::InputFile file(exr.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    out.min_x = dw.min.x;
    out.min_y = dw.min.y;
    out.width = dw.max.x - dw.min.x + 1;
    out.height = dw.max.y - dw.min.y + 1;
    const std::size_t n = static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height);
    // 16-bit staging for HALF channels; FLOAT and UINT land directly in the 32-bit bit arrays.
    std::vector<std::vector<std::uint16_t>> halves;
    Imf::FrameBuffer fb;
    for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it) {
      const Imf::Channel& ch = it.channel();
      if (ch.xSampling != 1 || ch.ySampling != 1) {
        throw Error(exr.string() + ": channel " + it.name() + " is subsampled; frame checksums need full-resolution channels");
      }
      FrameChannel c;
      c.name = it.name();
      c.type = static_cast<ChannelType>(ch.type);
      c.bits.assign(n, 0u);
      out.channels.push_back(std::move(c));
    }
    halves.resize(out.channels.size());
    for (std::size_t k = 0; k < out.channels.size(); ++k) {
      FrameChannel& c = out.channels[k];
      if (c.type == ChannelType::kHalf) {
        halves[k].assign(n, 0u);
        fb.insert(c.name, Imf::Slice::Make(Imf::HALF, halves[k].data(), dw, sizeof(std::uint16_t),
                                           sizeof(std::uint16_t) * static_cast<std::size_t>(out.width)));
      } else {
        fb.insert(c.name, Imf::Slice::Make(c.type == ChannelType::kFloat ? Imf::FLOAT : Imf::UINT, c.bits.data(), dw,
                                           sizeof(std::uint32_t), sizeof(std::uint32_t) * static_cast<std::size_t>(out.width)));
      }
    }
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    for (std::size_t k = 0; k < out.channels.size(); ++k) {
      if (out.channels[k].type != ChannelType::kHalf) continue;
      std::copy(halves[k].begin(), halves[k].end(), out.channels[k].bits.begin());
    }
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(exr.string() + ": cannot read EXR: " + e.what());
  }
  std::sort(out.channels.begin(), out.channels.end(),
            [](const FrameChannel& a, const FrameChannel& b) { return std::strcmp(a.name.c_str(), b.name.c_str()) < 0; });
  return out;
}

std::string frame_checksum(const FramePixels& p) {
  Sha256 h;
  std::string head = "flythrough-frame-checksum";
  put_u32(head, 1u);
  put_u32(head, static_cast<std::uint32_t>(p.min_x));
  put_u32(head, static_cast<std::uint32_t>(p.min_y));
  put_u32(head, static_cast<std::uint32_t>(p.width));
  put_u32(head, static_cast<std::uint32_t>(p.height));
  put_u32(head, static_cast<std::uint32_t>(p.channels.size()));
  for (const FrameChannel& c : p.channels) {
    put_u32(head, static_cast<std::uint32_t>(c.name.size()));
    head += c.name;
    put_u32(head, static_cast<std::uint32_t>(c.type));
  }
  h.update(head);
  std::string block;
  for (const FrameChannel& c : p.channels) {
    const int bytes = c.type == ChannelType::kHalf ? 2 : 4;
    block.clear();
    block.reserve(c.bits.size() * static_cast<std::size_t>(bytes));
    for (const std::uint32_t b : c.bits)
      for (int i = 0; i < bytes; ++i) block += static_cast<char>((b >> (8 * i)) & 0xffu);
    h.update(block);
  }
  return h.hex_digest();
}

std::string file_checksum(const std::filesystem::path& exr) { return frame_checksum(read_frame_pixels(exr)); }

FrameDifference compare_frames(const FramePixels& a, const FramePixels& b) {
  FrameDifference d;
  if (a.width != b.width || a.height != b.height || a.min_x != b.min_x || a.min_y != b.min_y) {
    d.why = "image sizes differ (" + std::to_string(a.width) + "x" + std::to_string(a.height) + " vs " +
            std::to_string(b.width) + "x" + std::to_string(b.height) + ")";
    return d;
  }
  d.comparable = true;
  bool any_beauty = false;
  for (const FrameChannel& c : a.channels) any_beauty |= is_beauty(c.name) && b.find(c.name) != nullptr;
  double sq = 0.0;
  std::size_t count = 0;
  std::string only;
  for (const FrameChannel& ca : a.channels) {
    const FrameChannel* cb = b.find(ca.name);
    if (cb == nullptr) {
      only += (only.empty() ? "" : ", ") + ca.name;
      continue;
    }
    const bool in_psnr = !any_beauty || is_beauty(ca.name);
    for (std::size_t i = 0; i < ca.bits.size(); ++i) {
      const double va = ca.value(i), vb = cb->value(i);
      const bool same_bits = ca.type == cb->type && ca.bits[i] == cb->bits[i];
      if (!same_bits) ++d.differing;
      double diff = 0.0;
      if (!same_bits && !(std::isnan(va) && std::isnan(vb)) && va != vb) {
        diff = std::isfinite(va) && std::isfinite(vb) ? std::abs(vb - va) : std::numeric_limits<double>::infinity();
      }
      if (diff > d.max_abs) {
        d.max_abs = diff;
        d.max_channel = ca.name;
        d.max_x = a.min_x + static_cast<int>(i % static_cast<std::size_t>(a.width));
        d.max_y = a.min_y + static_cast<int>(i / static_cast<std::size_t>(a.width));
      }
      if (in_psnr && std::isfinite(va) && std::isfinite(vb)) {
        sq += (vb - va) * (vb - va);
        ++count;
      }
    }
  }
  for (const FrameChannel& cb : b.channels)
    if (a.find(cb.name) == nullptr) only += (only.empty() ? "" : ", ") + cb.name;
  if (!only.empty()) d.why = "channels in one image only: " + only;
  const double mse = count > 0 ? sq / static_cast<double>(count) : 0.0;
  d.psnr_db = mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
  return d;
}

void write_difference_exr(const std::filesystem::path& path, const FramePixels& a, const FramePixels& b) {
  if (a.width != b.width || a.height != b.height || a.min_x != b.min_x || a.min_y != b.min_y) {
    throw Error(path.string() + ": cannot write a difference of images of different sizes");
  }
  const Imath::Box2i dw(Imath::V2i(a.min_x, a.min_y), Imath::V2i(a.min_x + a.width - 1, a.min_y + a.height - 1));
  Imf::Header header(dw, dw);
  header.compression() = Imf::ZIP_COMPRESSION;
  Imf::FrameBuffer fb;
  std::vector<std::vector<float>> planes;
  planes.reserve(a.channels.size());
  for (const FrameChannel& ca : a.channels) {
    const FrameChannel* cb = b.find(ca.name);
    if (cb == nullptr) continue;
    std::vector<float>& plane = planes.emplace_back(ca.bits.size(), 0.0f);
    for (std::size_t i = 0; i < ca.bits.size(); ++i) {
      const double va = ca.value(i), vb = cb->value(i);
      if (ca.bits[i] == cb->bits[i] || (std::isnan(va) && std::isnan(vb)) || va == vb) continue;
      const double d = std::abs(vb - va);
      plane[i] = std::isfinite(d) && d <= kDifferenceMarker ? static_cast<float>(d) : kDifferenceMarker;
    }
    header.channels().insert(ca.name, Imf::Channel(Imf::FLOAT));
    fb.insert(ca.name, Imf::Slice::Make(Imf::FLOAT, plane.data(), dw, sizeof(float),
                                        sizeof(float) * static_cast<std::size_t>(a.width)));
  }
  write_exr_file(path, header, fb, a.height);
}

}  // namespace renderer
