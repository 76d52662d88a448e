// flythrough poses: the camera of every frame as CSV or JSON (docs/shot-format.md, "Poses").
#include "animation/camera_rig.h"
#include "app/commands.h"
#include "app/pose_table.h"
#include "app/render_job.h"
#include "scenes/gltf_loader.h"
#include "scenes/scene_animator.h"
#include "scenes/shot.h"

#include <cstdio>

namespace app {

namespace {

// The shot as `render` would fly it: a shot file, the default shot, or a .gltf/.glb model
// (loaded once and framed from its bounds, as `render MODEL` does).
scenes::Shot shot_of(const PosesOptions& opt) {
  if (opt.shot && scenes::is_gltf_file(*opt.shot)) {
    RenderOptions ro;
    ro.shot = *opt.shot;
    return prepare_job(ro).shot;
  }
  scenes::Shot shot = opt.shot ? scenes::load_shot(*opt.shot) : scenes::default_shot();
  if (shot.scene.use_camera) {  // the camera lives in the glTF file
    std::vector<scenes::GltfCamera> cameras;
    scenes::SceneAnimator animator;
    scenes::load_scene(shot.scene, &cameras, nullptr, &animator);
    scenes::use_scene_camera(shot, cameras, &animator);
  }
  return shot;
}

}  // namespace

int run_poses(const PosesOptions& opt) {
  const scenes::Shot shot = shot_of(opt);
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
