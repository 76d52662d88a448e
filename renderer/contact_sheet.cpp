#include "renderer/contact_sheet.h"

#include "renderer/atomic_file.h"
#include "renderer/error.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

namespace renderer {
namespace {

constexpr int kGutter = 4;
constexpr const char* kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

OIIO::ImageBuf to_imagebuf(const Image& img) {
  OIIO::ImageSpec spec(img.width, img.height, 4, OIIO::TypeDesc::FLOAT);
  OIIO::ImageBuf buf(spec);
  buf.set_pixels(OIIO::ROI(0, img.width, 0, img.height, 0, 1, 0, 4), OIIO::TypeDesc::FLOAT, img.pixels.data());
  return buf;
}

}  // namespace

struct ContactSheet::Impl {
  int columns = 1;
  int cell_width = 1;
  int cell_height = 0;
  std::vector<std::string> labels;
  std::vector<OIIO::ImageBuf> cells;  // RGB float, linear, cell size
};

ContactSheet::ContactSheet(int columns, int cell_width) : impl_(std::make_unique<Impl>()) {
  impl_->columns = std::max(columns, 1);
  impl_->cell_width = std::max(cell_width, 8);
}

ContactSheet::~ContactSheet() = default;

int ContactSheet::size() const { return static_cast<int>(impl_->cells.size()); }

void ContactSheet::add(const std::string& label, const Image& frame) {
  if (frame.width <= 0 || frame.height <= 0) throw Error("contact sheet: empty frame for '" + label + "'");
  if (impl_->cell_height == 0) {
    impl_->cell_height = std::max(
        1, static_cast<int>(std::lround(static_cast<double>(impl_->cell_width) * frame.height / frame.width)));
  }
  const OIIO::ImageBuf rgb = OIIO::ImageBufAlgo::channels(to_imagebuf(frame), 3, {0, 1, 2});
  OIIO::ImageBuf small = OIIO::ImageBufAlgo::resize(rgb, "", 0.0f, OIIO::ROI(0, impl_->cell_width, 0, impl_->cell_height, 0, 1, 0, 3));
  if (small.has_error()) throw Error("contact sheet: resize failed: " + small.geterror());
  impl_->cells.push_back(std::move(small));
  impl_->labels.push_back(label);
}

void ContactSheet::write(const std::filesystem::path& path) const {
  if (impl_->cells.empty()) throw Error(path.string() + ": contact sheet has no frames");
  const int n = size();
  const int cols = std::min(impl_->columns, n);
  const int rows = (n + cols - 1) / cols;
  const int w = cols * impl_->cell_width + (cols + 1) * kGutter;
  const int h = rows * impl_->cell_height + (rows + 1) * kGutter;
  OIIO::ImageBuf sheet(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT));
  const float gutter[3] = {0.02f, 0.02f, 0.02f};
  OIIO::ImageBufAlgo::fill(sheet, gutter);
  for (int i = 0; i < n; ++i) {
    const int x = kGutter + (i % cols) * (impl_->cell_width + kGutter);
    const int y = kGutter + (i / cols) * (impl_->cell_height + kGutter);
    OIIO::ImageBufAlgo::paste(sheet, x, y, 0, 0, impl_->cells[static_cast<std::size_t>(i)]);
  }

  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const bool png = ext == ".png";
  if (!png && ext != ".exr") throw Error(path.string() + ": contact sheet must be .png or .exr");
  OIIO::ImageBuf out = sheet;
  if (png) {
    out = OIIO::ImageBufAlgo::colorconvert(sheet, "linear", "sRGB", false);
    out = OIIO::ImageBufAlgo::clamp(out, 0.0f, 1.0f);
  }
  // Labels: white text with a shadow, top-left of each cell.
  const bool have_font = std::filesystem::exists(kFont);
  const int font_size = std::clamp(impl_->cell_height / 12, 10, 28);
  for (int i = 0; i < n && have_font; ++i) {
    const int x = kGutter + (i % cols) * (impl_->cell_width + kGutter) + font_size / 2;
    const int y = kGutter + (i / cols) * (impl_->cell_height + kGutter) + font_size + font_size / 4;
    const float white[3] = {1.0f, 1.0f, 1.0f};
    OIIO::ImageBufAlgo::render_text(out, x, y, impl_->labels[static_cast<std::size_t>(i)], font_size, kFont, white,
                                    OIIO::ImageBufAlgo::TextAlignX::Left, OIIO::ImageBufAlgo::TextAlignY::Baseline, 2);
  }
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    // The temporary's name lacks the extension: name the format explicitly.
    if (!out.write(tmp.string(), png ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::HALF, png ? "png" : "openexr")) {
      throw Error(path.string() + ": cannot write contact sheet: " + out.geterror());
    }
  });
}

}  // namespace renderer
