// renderer/contact_sheet.h: a grid of labelled thumbnails of rendered frames, as PNG or EXR.
//
//   renderer::ContactSheet sheet(/*columns=*/4, /*cell_width=*/320);
//   sheet.add("frame 12  t=0.50 s", image);   // keeps a resized copy, not the frame
//   sheet.write("out/contact_sheet.png");     // throws renderer::Error on failure
//
// Thumbnails are resized with OpenImageIO's default filter (Lanczos when shrinking); for PNG
// they are converted from linear to sRGB (OpenImageIO colour conversion) and clamped to [0, 1];
// EXR keeps linear half floats. Labels are drawn with OpenImageIO's render_text in DejaVu Sans
// when available (a sheet without labels is written if no font can be found). Cells are
// `cell_width` wide with the frames' aspect ratio; a 4-pixel dark gutter separates them.
#pragma once

#include "renderer/image.h"

#include <filesystem>
#include <memory>
#include <string>

namespace renderer {

class ContactSheet {
 public:
  ContactSheet(int columns, int cell_width);
  ~ContactSheet();
  ContactSheet(const ContactSheet&) = delete;
  ContactSheet& operator=(const ContactSheet&) = delete;

  // Adds a cell (row-major order). frame must be non-empty; its aspect sets the cell height of
  // the first cell, later frames are fitted to the same cell size.
  void add(const std::string& label, const Image& frame);
  int size() const;

  // Writes the sheet; the format follows the extension (.png or .exr). Atomic. Throws
  // renderer::Error when there are no cells or the write fails.
  void write(const std::filesystem::path& path) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace renderer
