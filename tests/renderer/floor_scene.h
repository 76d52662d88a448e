// tests/renderer/floor_scene.h: the open floor the integrator tests light and look at.
#pragma once

#include "renderer/camera.h"
#include "renderer/image.h"
#include "renderer/scene_desc.h"

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include <numbers>

namespace test_support {

using renderer::Camera;
using renderer::Image;
using renderer::Mesh;
using renderer::SceneDesc;

// A 400 m square floor at y = 0 with one material.
inline SceneDesc floor_scene(const glm::vec3& albedo) {
  SceneDesc d;
  d.materials.push_back({.base_color = albedo});
  Mesh m;
  m.name = "floor";
  m.positions = {{-200, 0, -200}, {200, 0, -200}, {200, 0, 200}, {-200, 0, 200}};
  m.triangles = {{0, 2, 1}, {0, 3, 2}};
  d.meshes.push_back(m);
  return d;
}

// Camera 2 m above the floor looking straight down: every pixel sees the floor.
inline Camera down_camera(int w, int h) {
  const glm::dquat down = glm::angleAxis(-std::numbers::pi / 2, glm::dvec3(1, 0, 0));
  return Camera({0, 2, 0}, down, 0.6, w, h);
}

// The mean of the image's RGB over all pixels.
inline glm::dvec3 mean_rgb(const Image& img) {
  glm::dvec3 s(0.0);
  for (const auto& p : img.pixels) s += glm::dvec3(p);
  return s / static_cast<double>(img.pixels.size());
}

}  // namespace test_support
