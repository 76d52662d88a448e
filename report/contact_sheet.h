// report/contact_sheet.h: a grid of labelled thumbnails of rendered frames, as PNG or EXR.
//
//   report::ContactSheet sheet(/*columns=*/4, /*cell_width=*/320);
//   sheet.add("frame 12  t=0.50 s", image);   // keeps a resized copy, not the frame
//   sheet.write("out/contact_sheet.png");     // throws renderer::Error on failure
//
// Thumbnails are resized with OpenImageIO's default filter (Lanczos when shrinking); for PNG
// they are converted from linear to sRGB (OpenImageIO colour conversion) and clamped to [0, 1];
// EXR keeps linear half floats. Labels are drawn with OpenImageIO's render_text in DejaVu Sans
// when available (a sheet without labels is written if no font can be found). Cells are
// `cell_width` wide with the frames' aspect ratio; a 4-pixel dark gutter separates them.
//
// LabelledGrid is the same for a table of frames: rows x columns of cells, each row labelled in
// a band on the left and each column in a band on top (e.g. framing variants x times):
//   report::LabelledGrid grid(2, 6, 240, 135, report::LabelledGrid::label_width_for(names));
//   grid.set_row_label(0, "focus");  grid.set_column_label(3, "t=1.50 s");
//   grid.set_cell(0, 3, image);  grid.write("out/compare/contact_sheet.png");
#pragma once

#include "renderer/image.h"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace report {

// The label font (DejaVu Sans from fonts-dejavu-core), or an empty path when it is missing.
std::filesystem::path label_font();

class ContactSheet {
 public:
  ContactSheet(int columns, int cell_width);
  ~ContactSheet();
  ContactSheet(const ContactSheet&) = delete;
  ContactSheet& operator=(const ContactSheet&) = delete;

  // Adds a cell (row-major order). frame must be non-empty; its aspect sets the cell height of
  // the first cell, later frames are fitted to the same cell size.
  void add(const std::string& label, const renderer::Image& frame);
  int size() const;

  // Writes the sheet; the format follows the extension (.png or .exr). Atomic. Throws
  // renderer::Error when there are no cells or the write fails.
  void write(const std::filesystem::path& path) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class LabelledGrid {
 public:
  static constexpr int kGutter = 4;         // pixels between cells and around the grid
  static constexpr int kFontSize = 14;      // pixels, labels
  static constexpr int kHeaderHeight = 24;  // pixels, the band of column labels on top

  // rows, columns >= 1; cell_width, cell_height >= 1 pixels; label_width >= 0 pixels, the band of
  // row labels on the left. Throws renderer::Error for sizes out of range. Cells start dark.
  LabelledGrid(int rows, int columns, int cell_width, int cell_height, int label_width);
  ~LabelledGrid();
  LabelledGrid(const LabelledGrid&) = delete;
  LabelledGrid& operator=(const LabelledGrid&) = delete;

  // Band width that fits the widest of `labels` at kFontSize (with padding), at least 64 pixels.
  static int label_width_for(const std::vector<std::string>& labels);

  void set_row_label(int row, const std::string& label);
  void set_column_label(int column, const std::string& label);
  // Copies `frame` into the cell (resized when its size differs from the cell's). Throws
  // renderer::Error for an index out of range or an empty frame.
  void set_cell(int row, int column, const renderer::Image& frame);

  // Sheet size: width = label_width + columns (cell_width + kGutter) + kGutter,
  // height = kHeaderHeight + rows (cell_height + kGutter) + kGutter.
  int width() const;
  int height() const;
  // Top-left pixel of cell (row, column) on the sheet.
  int cell_x(int column) const;
  int cell_y(int row) const;

  // Writes the sheet: .png (sRGB, 8 bit) or .exr (linear half), labels in white on the dark
  // background (none when no font is installed). Atomic. Throws renderer::Error on failure.
  void write(const std::filesystem::path& path) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace report
