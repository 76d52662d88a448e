#include "report/contact_sheet.h"

#include "renderer/error.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>
#include <unistd.h>

namespace report {

using renderer::Error;
using renderer::Image;
namespace {

TEST(ContactSheet, LaysOutCellsInAGridAndWritesPng) {
  const auto dir = std::filesystem::temp_directory_path() / ("flythrough_sheet_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  ContactSheet sheet(2, 40);
  Image frame(80, 40);
  for (auto& p : frame.pixels) p = glm::vec4(0.5f, 0.2f, 0.1f, 1.0f);
  for (int i = 0; i < 3; ++i) sheet.add("frame " + std::to_string(i), frame);
  EXPECT_EQ(sheet.size(), 3);
  const auto path = dir / "sheet.png";
  sheet.write(path);
  auto in = OIIO::ImageInput::open(path.string());
  ASSERT_TRUE(in);
  // 2 columns x 2 rows of 40 x 20 cells with 4-pixel gutters.
  EXPECT_EQ(in->spec().width, 2 * 40 + 3 * 4);
  EXPECT_EQ(in->spec().height, 2 * 20 + 3 * 4);
  EXPECT_EQ(in->spec().nchannels, 3);
  in->close();
  EXPECT_THROW(ContactSheet(1, 10).write(dir / "empty.png"), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "empty.png"));
  std::filesystem::remove_all(dir);
}

// Reads a PNG's 8-bit RGB pixels; width and height into w, h.
std::vector<unsigned char> read_png(const std::filesystem::path& p, int& w, int& h) {
  auto in = OIIO::ImageInput::open(p.string());
  EXPECT_TRUE(in);
  if (!in) return {};
  w = in->spec().width;
  h = in->spec().height;
  std::vector<unsigned char> px(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  EXPECT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data()));
  in->close();
  return px;
}

// Pixels in [x0, x1) x [y0, y1) brighter than the dark background (gutter 0.02 linear = 39 sRGB).
int bright_pixels(const std::vector<unsigned char>& px, int w, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) n += px[(static_cast<std::size_t>(y) * w + x) * 3] > 100 ? 1 : 0;
  }
  return n;
}

TEST(LabelledGrid, HasTheGridSizeAndLabelsInItsBands) {
  const auto dir = std::filesystem::temp_directory_path() / ("flythrough_grid_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::vector<std::string> rows = {"focus", "tangent+rmf"};
  const int label_w = LabelledGrid::label_width_for(rows);
  EXPECT_GE(label_w, 64);
  LabelledGrid grid(2, 3, 96, 54, label_w);
  EXPECT_EQ(grid.width(), label_w + 3 * (96 + LabelledGrid::kGutter) + LabelledGrid::kGutter);
  EXPECT_EQ(grid.height(), LabelledGrid::kHeaderHeight + 2 * (54 + LabelledGrid::kGutter) + LabelledGrid::kGutter);
  Image frame(48, 27);  // resized to the cell
  for (auto& p : frame.pixels) p = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
  for (int r = 0; r < 2; ++r) {
    grid.set_row_label(r, rows[static_cast<std::size_t>(r)]);
    for (int c = 0; c < 3; ++c) grid.set_cell(r, c, frame);
  }
  grid.set_column_label(1, "t=1.00 s");
  EXPECT_THROW(grid.set_cell(2, 0, frame), Error);
  EXPECT_THROW(grid.set_column_label(3, "x"), Error);
  EXPECT_THROW(LabelledGrid(0, 1, 8, 8, 0), Error);
  grid.write(dir / "grid.png");
  grid.write(dir / "grid.exr");
  int w = 0, h = 0;
  const auto px = read_png(dir / "grid.png", w, h);
  ASSERT_EQ(w, grid.width());
  ASSERT_EQ(h, grid.height());
  // Cells hold the frame (0.5 linear is 188 in sRGB).
  EXPECT_NEAR(px[(static_cast<std::size_t>(grid.cell_y(1) + 27) * w + grid.cell_x(2) + 48) * 3], 188, 2);
  if (!label_font().empty()) {
    // Row labels in the left band, the one column label in the top band above column 1 only.
    EXPECT_GT(bright_pixels(px, w, 0, grid.cell_y(0), label_w, grid.cell_y(0) + 54), 10);
    EXPECT_GT(bright_pixels(px, w, 0, grid.cell_y(1), label_w, grid.cell_y(1) + 54), 10);
    EXPECT_GT(bright_pixels(px, w, grid.cell_x(1), 0, grid.cell_x(1) + 96, LabelledGrid::kHeaderHeight), 5);
    EXPECT_EQ(bright_pixels(px, w, grid.cell_x(0), 0, grid.cell_x(0) + 96, LabelledGrid::kHeaderHeight), 0);
  }
  auto exr = OIIO::ImageInput::open((dir / "grid.exr").string());
  ASSERT_TRUE(exr);
  EXPECT_EQ(exr->spec().width, grid.width());
  EXPECT_EQ(exr->spec().format, OIIO::TypeDesc::HALF);
  exr->close();
  EXPECT_THROW(grid.write(dir / "grid.jpg"), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "grid.jpg"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace report
