#include "app/pose_table.h"

#include <numbers>

namespace app {

void write_pose_csv_row(std::FILE* out, int frame, const animation::Pose& p) {
  const glm::dvec3 fw = p.forward(), up = p.up();
  const double fov_deg = p.fov_y_rad * 180.0 / std::numbers::pi;
  std::fprintf(out, "%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
               frame, p.time, p.distance, p.position.x, p.position.y, p.position.z, p.orientation.w, p.orientation.x,
               p.orientation.y, p.orientation.z, fw.x, fw.y, fw.z, up.x, up.y, up.z, fov_deg, p.aperture_radius, p.focus_distance);
}

void write_pose_json(std::FILE* out, int frame, const animation::Pose& p) {
  const glm::dvec3 fw = p.forward(), up = p.up();
  const double fov_deg = p.fov_y_rad * 180.0 / std::numbers::pi;
  std::fprintf(out,
               "  {\"frame\": %d, \"time\": %.17g, \"distance\": %.17g, \"position\": [%.17g, %.17g, %.17g], "
               "\"quaternion\": [%.17g, %.17g, %.17g, %.17g], \"forward\": [%.17g, %.17g, %.17g], "
               "\"up\": [%.17g, %.17g, %.17g], \"fov_y\": %.17g, \"aperture_radius\": %.17g, \"focus_distance\": %.17g}",
               frame, p.time, p.distance, p.position.x, p.position.y, p.position.z, p.orientation.w, p.orientation.x,
               p.orientation.y, p.orientation.z, fw.x, fw.y, fw.z, up.x, up.y, up.z, fov_deg, p.aperture_radius, p.focus_distance);
}

}  // namespace app
