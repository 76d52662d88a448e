#include "renderer/contact_sheet.h"

#include "renderer/error.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>

namespace renderer {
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

}  // namespace
}  // namespace renderer
