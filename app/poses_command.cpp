// flythrough poses: the camera of every frame as CSV or JSON (docs/shot-format.md, "Poses").
#include "animation/camera_rig.h"
#include "app/commands.h"
#include "scenes/gltf_loader.h"
#include "scenes/shot.h"

#include <cstdio>
#include <numbers>

namespace app {

int run_poses(const PosesOptions& opt) {
  scenes::Shot shot = opt.shot ? scenes::load_shot(*opt.shot) : scenes::default_shot();
  if (shot.scene.use_camera) {  // the camera lives in the glTF file
    std::vector<scenes::GltfCamera> cameras;
    scenes::load_scene(shot.scene, &cameras);
    scenes::use_scene_camera(shot, cameras);
  }
  const animation::CameraRig rig(shot.camera);
  const bool json = opt.format == "json";
  if (json) std::printf("[\n");
  else std::printf("frame,time,distance,px,py,pz,qw,qx,qy,qz,fx,fy,fz,ux,uy,uz,fov_y\n");
  for (int f = shot.first_frame(); f <= shot.last_frame(); ++f) {
    const animation::Pose p = rig.pose(shot.frame_time(f));
    const glm::dvec3 fw = p.forward(), up = p.up();
    const double fov_deg = p.fov_y_rad * 180.0 / std::numbers::pi;
    if (json) {
      std::printf("  {\"frame\": %d, \"time\": %.17g, \"distance\": %.17g, \"position\": [%.17g, %.17g, %.17g], "
                  "\"quaternion\": [%.17g, %.17g, %.17g, %.17g], \"forward\": [%.17g, %.17g, %.17g], "
                  "\"up\": [%.17g, %.17g, %.17g], \"fov_y\": %.17g}%s\n",
                  f, p.time, p.distance, p.position.x, p.position.y, p.position.z, p.orientation.w, p.orientation.x,
                  p.orientation.y, p.orientation.z, fw.x, fw.y, fw.z, up.x, up.y, up.z, fov_deg,
                  f == shot.last_frame() ? "" : ",");
    } else {
      std::printf("%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                  f, p.time, p.distance, p.position.x, p.position.y, p.position.z, p.orientation.w, p.orientation.x,
                  p.orientation.y, p.orientation.z, fw.x, fw.y, fw.z, up.x, up.y, up.z, fov_deg);
    }
  }
  if (json) std::printf("]\n");
  return kExitOk;
}

}  // namespace app
