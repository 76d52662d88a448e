// flythrough poses: the camera of every frame as CSV or JSON (docs/shot-format.md, "Poses").
#include "animation/camera_rig.h"
#include "app/commands.h"
#include "app/pose_table.h"
#include "app/shot_input.h"
#include "scenes/shot.h"

#include <cstdio>

namespace app {

int run_poses(const PosesOptions& opt) {
  // The shot as `render` would fly it (a model framed from its bounds, a glTF camera applied).
  ShotInput in = read_shot_input(opt.shot);
  apply_scene_camera(in);
  const scenes::Shot& shot = in.shot;
  const animation::CameraRig rig(shot.camera);
  const bool json = opt.format == "json";
  std::fputs(json ? "[\n" : kPoseCsvHeader, stdout);
  for (int f = shot.first_frame(); f <= shot.last_frame(); ++f) {
    const animation::Pose p = rig.pose(shot.frame_time(f));
    if (json) {
      write_pose_json(stdout, f, p);
      std::fputs(f == shot.last_frame() ? "\n" : ",\n", stdout);
    } else {
      write_pose_csv_row(stdout, f, p);
    }
  }
  if (json) std::printf("]\n");
  return kExitOk;
}

}  // namespace app
