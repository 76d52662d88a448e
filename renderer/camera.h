// renderer/camera.h: a pinhole or orthographic camera from a pose, with its pixel <-> world
// mapping.
//
//   renderer::Camera cam(position, orientation, fov_y_rad, 640, 360);
//   renderer::Camera top = renderer::Camera::orthographic(position, orientation, 20.0, 640, 360);
//   glm::vec3 d = cam.direction(320.0f, 180.0f);   // through the image centre: the view axis
//   auto px = cam.project(world_point);            // pixel coordinates, if in front
//
// Conventions: right-handed camera space looking down -z with +y up (glTF). Image coordinates
// are in pixels with (0, 0) the top-left corner of the image, x right, y down; pixel (i, j)
// covers [i, i+1) x [j, j+1) and its centre is (i + 0.5, j + 0.5). The pixel-to-direction map is
// baked into one affine basis per camera (as Embree's tutorial camera does). Square pixels.
// Pinhole rays start at the camera position; orthographic rays start on the camera's image
// plane (the plane through the position facing the view axis) and all run along the view axis,
// so nothing behind that plane is seen.
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <optional>

namespace renderer {

class Camera {
 public:
  // orientation: camera-to-world unit quaternion (normalised here); fov_y_rad in (0, pi);
  // width, height >= 1 pixels.
  Camera(const glm::dvec3& position, const glm::dquat& orientation, double fov_y_rad, int width, int height);
  // An orthographic camera that sees a `height_m` metres tall (> 0; clamped to >= 1e-9) window,
  // width = height_m x width / height (glTF's ymag is half of height_m).
  static Camera orthographic(const glm::dvec3& position, const glm::dquat& orientation, double height_m, int width, int height);

  bool is_orthographic() const { return ortho_; }
  int width() const { return width_; }
  int height() const { return height_; }
  glm::vec3 position() const { return glm::vec3(position_); }
  // Angle one pixel spans at the image centre, radians (for texture filtering footprints);
  // 0 for orthographic cameras.
  float pixel_angle() const { return ortho_ ? 0.0f : static_cast<float>(2.0 * tan_half_y_ / height_); }
  // Width of one pixel on the image plane in metres for orthographic cameras; 0 for pinhole.
  float pixel_size() const { return ortho_ ? static_cast<float>(2.0 * half_height_ / height_) : 0.0f; }
  // Unit view direction (the camera's -z axis in world space).
  glm::vec3 forward() const { return glm::vec3(orientation_ * glm::dvec3(0.0, 0.0, -1.0)); }

  // The camera ray through image point (x, y) in pixels: its origin and unit direction
  // (of the pinhole: the lens centre when a lens is set).
  glm::vec3 origin(float x, float y) const;
  glm::vec3 direction(float x, float y) const;

  // A thin lens (depth of field) for pinhole cameras: aperture radius in metres (0, the
  // default: a pinhole) and focus distance in metres along the view axis (> 0). The field of
  // view stays that of the pinhole (no focus breathing); the points in focus are those on the
  // plane at focus_distance, and a point at depth z (along the view axis) spreads into a disc
  // of diameter 2 r |1/S - 1/z| x (height / 2) / tan(fov_y / 2) pixels: the thin-lens circle
  // of confusion up to the factor S / (S - f), f the focal length (f << S for camera lenses).
  // Ignored by orthographic cameras. Non-finite or negative values are taken as 0 (no lens).
  void set_lens(double aperture_radius, double focus_distance);
  double aperture_radius() const { return lens_radius_; }
  double focus_distance() const { return focus_distance_; }
  // The camera ray through image point (x, y) from the lens point of (u1, u2) in [0, 1)^2
  // (Shirley-Chiu concentric map onto the aperture disc); without a lens origin() and
  // direction(), whatever u1, u2.
  void ray(float x, float y, float u1, float u2, glm::vec3& origin, glm::vec3& direction) const;

  // Image point of a world point, or nullopt when it is not in front of the camera (camera-space
  // z >= 0 for pinhole; z > 0 for orthographic). The result may lie outside the image.
  std::optional<glm::dvec2> project(const glm::dvec3& world) const;

  // camera_from_world: world -> our camera space (-z forward), rigid.
  glm::dmat4 camera_from_world() const;
  // ndc_from_world: projective map to NDC in OpenEXR's sense, (0, 0) top-left and (1, 1)
  // bottom-right of the image after dividing by w; z carries 1 / depth (pinhole) or -depth
  // (orthographic, where w = 1). Column vectors.
  glm::dmat4 ndc_from_world() const;

 private:
  glm::dvec3 position_;
  glm::dquat orientation_;
  bool ortho_ = false;
  double tan_half_y_ = 0.0;    // pinhole
  double half_height_ = 0.0;   // orthographic, metres
  double aspect_ = 1.0;
  int width_ = 1, height_ = 1;
  // pinhole: direction(x, y) = normalize(x * du_ + y * dv_ + d0_);
  // orthographic: origin(x, y) = x * du_ + y * dv_ + d0_, direction = forward.
  glm::vec3 du_{0.0f}, dv_{0.0f}, d0_{0.0f}, forward_{0.0f, 0.0f, -1.0f};
  glm::vec3 right_{1.0f, 0.0f, 0.0f}, up_{0.0f, 1.0f, 0.0f};
  double lens_radius_ = 0.0, focus_distance_ = 0.0;
};

}  // namespace renderer
