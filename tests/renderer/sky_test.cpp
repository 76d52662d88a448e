#include "renderer/sky.h"

#include <OpenImageIO/imageio.h>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <vector>

namespace renderer {
namespace {

TEST(Sky, ConstantSkyIsTheSameEverywhere) {
  Sky sky;
  sky.type = Sky::Type::kConstant;
  sky.constant = glm::vec3(0.3f, 0.6f, 0.9f);
  const Sun sun;
  for (const glm::vec3& d : {glm::vec3(0, 1, 0), glm::vec3(0, -1, 0), glm::normalize(sun.direction)}) {
    EXPECT_EQ(sky_radiance(sky, sun, d), sky.constant);
  }
}

TEST(Sky, EnvironmentMapIsLatitudeLongitude) {
  // 8 x 4 map: top half red, bottom half blue, and one green texel in the centre column of the
  // upper-middle row (looking down -z, slightly up).
  const auto path = std::filesystem::temp_directory_path() / ("flythrough_env_" + std::to_string(::getpid()) + ".exr");
  std::vector<float> px(8 * 4 * 3, 0.0f);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) {
      float* p = &px[static_cast<std::size_t>((y * 8 + x) * 3)];
      if (y < 2) p[0] = 2.0f;
      else p[2] = 1.0f;
      if (y == 1 && (x == 3 || x == 4)) p[0] = 0.0f, p[1] = 5.0f;
    }
  auto out = OIIO::ImageOutput::create(path.string());
  ASSERT_TRUE(out);
  ASSERT_TRUE(out->open(path.string(), OIIO::ImageSpec(8, 4, 3, OIIO::TypeDesc::FLOAT)));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
  out->close();
  Sky sky;
  sky.type = Sky::Type::kEnvironment;
  sky.environment = std::make_shared<const Texture>(Texture::load(path.string(), Wrap::kRepeat, Wrap::kClamp));
  sky.intensity = 0.5f;
  const Sun sun;
  EXPECT_NEAR(sky_radiance(sky, sun, {0, 1, 0}).r, 1.0f, 1e-5f);   // top: red x 0.5
  EXPECT_NEAR(sky_radiance(sky, sun, {0, -1, 0}).b, 0.5f, 1e-5f);  // bottom: blue x 0.5
  // v = acos(y) / pi = 0.375 is the centre of row 1; -z is u = 0.5, between columns 3 and 4.
  const glm::vec3 d = glm::normalize(glm::vec3(0.0f, std::cos(0.375f * 3.14159265f), -std::sin(0.375f * 3.14159265f)));
  EXPECT_NEAR(sky_radiance(sky, sun, d).g, 2.5f, 1e-3f);
  std::filesystem::remove(path);
  EXPECT_THROW(Texture::load(path.string(), Wrap::kRepeat, Wrap::kClamp), std::exception);
}

}  // namespace
}  // namespace renderer
