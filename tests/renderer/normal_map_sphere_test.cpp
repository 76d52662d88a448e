// Shading normals on whole objects (shading.h: ensure_valid_reflection, the shadow-terminator
// lift): spheres with a strong normal map and smooth low-poly spheres in a white furnace keep
// what the furnace allows, and a normal-mapped metal sphere under a sky and sun has no black
// rings (no pixel far below its neighbourhood), like the plain geometric sphere.
#include "renderer/integrator.h"
#include "scenes/mesh_builder.h"

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace renderer {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

// A UV sphere with uvs (u around, v pole to pole) and tangents along +u.
Mesh uv_sphere(float radius, int segments, int rings, std::uint32_t material) {
  Mesh m;
  m.material = material;
  for (int j = 0; j <= rings; ++j) {
    const float v = static_cast<float>(j) / static_cast<float>(rings), theta = v * kPi;
    for (int i = 0; i <= segments; ++i) {
      const float u = static_cast<float>(i) / static_cast<float>(segments), phi = u * 2.0f * kPi;
      const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
      m.positions.push_back(radius * n);
      m.normals.push_back(n);
      m.uv0.push_back({u, v});
      m.tangents.push_back(glm::vec4(-std::sin(phi), 0.0f, -std::cos(phi), 1.0f));
    }
  }
  const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * (segments + 1) + i); };
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < segments; ++i) {
      m.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  return m;
}

// Bumps tilting normals by up to 54.7 degrees: n = (sin 2 pi k u, sin 2 pi k v, 1), normalised.
Texture bump_map(int size = 128, int k = 8) {
  std::vector<float> texels;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const float u = (static_cast<float>(x) + 0.5f) / static_cast<float>(size), v = (static_cast<float>(y) + 0.5f) / static_cast<float>(size);
      const glm::vec3 n = glm::normalize(glm::vec3(std::sin(2.0f * kPi * k * u), std::sin(2.0f * kPi * k * v), 1.0f));
      for (float c : {n.x, n.y, n.z}) texels.push_back(0.5f * c + 0.5f);
      texels.push_back(1.0f);
    }
  return Texture::from_float(size, size, 4, texels, Wrap::kRepeat, Wrap::kRepeat);
}
constexpr float kMaxTiltCos = 0.57735f;  // cos 54.7 degrees

Material white(bool metal, bool bumpy) {
  Material m{.base_color = glm::vec3(1.0f)};
  if (metal) m.metallic = 1.0f, m.roughness = 0.3f, m.specular = 1.0f;
  if (bumpy) m.normal_map.texture = 0;
  return m;
}

Image render_sphere(SceneDesc d, const Material& m, bool low_poly, int spp) {
  d.textures.push_back(bump_map());
  d.materials.push_back(m);
  Mesh sphere;
  if (low_poly) {
    scenes::add_icosphere(sphere, glm::vec3(0.0f), 1.0f, 1);  // 80 facets, smooth normals
  } else {
    sphere = uv_sphere(1.0f, 64, 32, 0);
  }
  d.meshes.push_back(sphere);
  const RayScene scene(d);
  return render_frame(scene, Camera({0, 0, 3.2}, glm::dquat(1, 0, 0, 0), 0.75, 64, 64),
                      {.integrator = Integrator::kPath, .spp = spp, .max_bounces = 8});
}

TEST(NormalMappedSpheres, InAWhiteFurnaceNoPixelIsDarkerThanTheFurnaceAllows) {
  // A convex white Lambert object in a furnace of radiance 1 is 1 everywhere. A shading normal
  // tilted by theta from the surface can send at most the part (1 - cos theta) / 2 of its
  // cosine lobe into the surface, where it is lost: a pixel keeps at least (1 + cos theta) / 2.
  SceneDesc d;
  d.sun.irradiance = glm::vec3(0.0f);
  d.sky = {.type = Sky::Type::kConstant, .constant = glm::vec3(1.0f)};
  struct Case {
    const char* name;
    Material m;
    bool low_poly;
    float floor;  // lowest pixel the furnace allows (minus noise)
  };
  const Case cases[] = {
      {"normal-mapped Lambert", white(false, true), false, 0.5f * (1.0f + kMaxTiltCos) - 0.05f},
      {"smooth low-poly Lambert", white(false, false), true, 0.93f},
      // Single-scattering GGX keeps less at grazing angles; never black.
      {"normal-mapped rough metal", white(true, true), false, 0.45f},
  };
  for (const Case& c : cases) {
    const Image img = render_sphere(d, c.m, c.low_poly, 64);
    float darkest = 2.0f;
    double mean = 0.0;
    int covered = 0;
    for (const auto& p : img.pixels) {
      if (p.a < 1.0f) continue;
      darkest = std::min(darkest, p.g);
      mean += p.g;
      ++covered;
    }
    SCOPED_TRACE(c.name);
    ASSERT_GT(covered, 1500);
    EXPECT_GE(darkest, c.floor);
    EXPECT_LE(mean / covered, 1.01);
  }
}

// Pixels of the object far darker than the median of their 5x5 neighbourhood (black rings).
int dark_outliers(const Image& img) {
  const int w = img.width, h = img.height;
  int count = 0;
  for (int y = 2; y < h - 2; ++y)
    for (int x = 2; x < w - 2; ++x) {
      std::vector<float> around;
      bool inside = true;
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const auto& p = img.pixels[static_cast<std::size_t>((y + dy) * w + x + dx)];
          inside &= p.a == 1.0f;
          around.push_back(p.g);
        }
      if (!inside) continue;
      std::nth_element(around.begin(), around.begin() + 12, around.end());
      count += img.pixels[static_cast<std::size_t>(y * w + x)].g < 0.01f * around[12];
    }
  return count;
}

TEST(NormalMappedSpheres, AMetalSphereUnderSkyAndSunHasNoBlackRings) {
  SceneDesc d;  // the analytic sky and the default sun
  const Image plain = render_sphere(d, white(true, false), false, 16);
  const Image bumpy = render_sphere(d, white(true, true), false, 16);
  EXPECT_EQ(dark_outliers(plain), 0);
  EXPECT_EQ(dark_outliers(bumpy), 0);
}

}  // namespace
}  // namespace renderer
