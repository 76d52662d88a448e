#include "report/plot.h"

#include "report/contact_sheet.h"
#include "renderer/error.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <unistd.h>
#include <vector>

namespace report {

using renderer::Error;
using renderer::Image;
namespace {

TEST(Plot, NiceTicksAreRoundNumbersInsideTheRange) {
  EXPECT_EQ(nice_ticks(0.0, 10.0, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(nice_ticks(-3.0, 3.0, 6), (std::vector<double>{-3, -2, -1, 0, 1, 2, 3}));
  const auto t = nice_ticks(0.013, 0.087, 4);  // step 0.02
  ASSERT_EQ(t.size(), 4u);
  EXPECT_NEAR(t[0], 0.02, 1e-15);
  EXPECT_NEAR(t[3], 0.08, 1e-15);
  EXPECT_TRUE(nice_ticks(1.0, 1.0, 5).empty());
  EXPECT_TRUE(nice_ticks(0.0, INFINITY, 5).empty());
}

TEST(Plot, DrawsOneColouredLinePerSeriesInItsPanel) {
  const auto dir = std::filesystem::temp_directory_path() / ("flythrough_plot_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::vector<double> x, a, b;
  for (int i = 0; i <= 100; ++i) {
    x.push_back(i * 0.04);
    a.push_back(10.0 * std::sin(i * 0.1));
    b.push_back(i == 50 ? NAN : 5.0);
  }
  const PlotPanel top{"speed", "deg/s", {{"a", x, a}, {"b", x, b}}};
  const PlotPanel bottom{"roll", "deg", {{"a", x, b}}};
  const auto path = dir / "plot.png";
  write_plot(path, {top, bottom}, {.width = 640, .panel_height = 200});
  auto in = OIIO::ImageInput::open(path.string());
  ASSERT_TRUE(in);
  const int w = in->spec().width, h = in->spec().height;
  EXPECT_EQ(w, 640);
  EXPECT_EQ(h, 400);
  std::vector<unsigned char> px(static_cast<std::size_t>(w) * h * 3);
  ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data()));
  in->close();
  // Count pixels of each series' colour in each panel.
  auto count = [&](int colour, int y0, int y1) {
    const glm::vec3 c = plot_colour(colour) * 255.0f;
    int n = 0;
    for (int y = y0; y < y1; ++y) {
      for (int i = 0; i < w; ++i) {
        const unsigned char* p = &px[(static_cast<std::size_t>(y) * w + i) * 3];
        n += std::abs(p[0] - c.r) < 3 && std::abs(p[1] - c.g) < 3 && std::abs(p[2] - c.b) < 3 ? 1 : 0;
      }
    }
    return n;
  };
  EXPECT_GT(count(0, 0, 200), 300);    // series a, top panel: a sine across the plot
  EXPECT_GT(count(1, 0, 200), 300);    // series b, top panel
  EXPECT_GT(count(0, 200, 400), 300);  // series a, bottom panel
  EXPECT_LT(count(1, 200, 400), 1);    // no series b in the bottom panel
  if (!label_font().empty()) {
    int dark = 0;  // text and axes
    for (std::size_t i = 0; i < px.size(); i += 3) dark += px[i] < 60 && px[i + 1] < 60 && px[i + 2] < 60 ? 1 : 0;
    EXPECT_GT(dark, 1000);
  }
  EXPECT_THROW(write_plot(dir / "none.png", {}), Error);
  EXPECT_THROW(write_plot(dir / "bad.png", {PlotPanel{"t", "y", {{"s", {1.0, 2.0}, {1.0}}}}}), Error);
  EXPECT_THROW(write_plot(dir / "plot.svg", {top}), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.png"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace report
