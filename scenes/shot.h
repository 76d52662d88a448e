// scenes/shot.h: a shot = scene + camera rig + output settings, from a JSON shot file.
//
//   scenes::Shot shot = scenes::load_shot("shots/city.json");   // throws scenes::InputError
//   animation::CameraRig rig(shot.camera);
//   for (int f = shot.first_frame(); f <= shot.last_frame(); ++f) rig.pose(shot.frame_time(f));
//
// docs/shot-format.md lists every key with its type, range, default and the keys it excludes;
// this parser is what that reference describes. The blocks:
//   scene     builtin | gltf (+ gltf_scene) | files [{gltf | builtin, translate, rotate_deg,
//             scale, ...}]; animation; use_camera; sky {analytic | constant | environment, sun};
//             point_size_px, line_width_px;
//   camera    path {linear | catmull-rom | kochanek-bartels | bspline | bezier, arc_length};
//             timing {duration + ease} | {key_times} | {speed}; look {focus | secant | tangent |
//             keys}; up {world | curve | frenet | rmf}; fov_y (keyed), roll_deg, projection,
//             ortho_height, lens;
//   output    dir, name, fps, resolution, spp, integrator, max_bounces, frames, max_frames,
//             aovs, shutter, motion_steps, portable;
//   deform    [{twist | taper | bend | ffd | blend, ...}] (deform_parse.h).
// Validation: every violation is an InputError naming the file and the JSON pointer. The
// document and every block are objects; unknown keys are errors (with a suggestion), repeated
// keys are errors, numbers must be finite, strings at most 4096 bytes; ranges, counts and the
// keys that exclude each other are checked as docs/shot-format.md lists them. Relative paths
// (scene files, output.dir) are relative to the shot file's folder.
#pragma once

#include "animation/camera_rig.h"
#include "renderer/camera.h"
#include "renderer/scene_desc.h"
#include "scenes/deform_parse.h"

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace scenes {

// One glTF file placed in the world: scale, then rotate (degrees about x, y, z in that order,
// R = Rz Ry Rx), then translate.
struct GltfFile {
  std::filesystem::path path;        // absolute, or relative to the working directory
  std::optional<std::string> builtin;  // instead of a file: a built-in scene, placed like one
  std::optional<std::string> scene;  // the file's scene by name or index; default: its default scene
  std::optional<std::string> animation;  // overrides SceneRef::animation for this file
  glm::dvec3 translate{0.0};
  glm::dvec3 rotate_deg{0.0};
  double scale = 1.0;
};

// scene.sky: replaces the scene's sky (and, with sun false, switches the sun off).
struct SkySpec {
  renderer::Sky::Type type = renderer::Sky::Type::kAnalytic;
  std::optional<glm::dvec3> zenith, horizon, ground;  // kAnalytic overrides
  glm::dvec3 color{1.0};                              // kConstant radiance
  std::filesystem::path file;                         // kEnvironment: equirectangular EXR/HDR/...
  double intensity = 1.0;                             // kEnvironment scale
  bool sun = true;                                    // default: true for analytic, else false
};

// What to render: a built-in scene, or glTF files (one for "gltf", several for "files").
struct SceneRef {
  std::string builtin = "city";  // name of a built-in scene (see builtin_scenes.h), when files is empty
  std::vector<GltfFile> files;
  std::optional<SkySpec> sky;
  std::optional<std::string> use_camera;  // a glTF camera node's name: the shot camera
  // Which of the glTF files' animations play: "all" (default), "none", a name or an index
  // (as text); a files entry may override it with its own "animation".
  std::string animation = "all";
  // glTF POINTS and LINES primitives: drawn this many pixels across (> 0, at most 64).
  double point_size_px = 4.0, line_width_px = 1.5;
};

// The renderer's scene for a SceneRef: the built-in scene, or the glTF files composed (each
// with its placement) under the default sun and sky. `cameras`, when given, receives the
// files' camera nodes (in world space); `warnings` the loader's warnings ("FILE: message", e.g.
// a missing texture image). Throws InputError.
// `animator`, when given, receives what the file animates (see scene_animator.h); the returned
// scene is the rest state with the animated meshes and instances marked dynamic.
struct GltfCamera;
class SceneAnimator;
renderer::SceneDesc load_scene(const SceneRef& ref, std::vector<GltfCamera>* cameras = nullptr,
                               std::vector<std::string>* warnings = nullptr, SceneAnimator* animator = nullptr);

// output.max_frames by default: 1,000,000 frames (11.6 hours at 24 fps).
inline constexpr int kDefaultMaxFrames = 1'000'000;

struct OutputSpec {
  std::filesystem::path dir = "out/default";
  std::string name = "frame.####.exr";
  double fps = 24.0;
  int width = 640;
  int height = 360;
  int spp = 4;
  std::string integrator = "direct";          // preview | direct | path
  int max_bounces = 8;                        // path: bounces after the camera ray
  std::optional<std::pair<int, int>> frames;  // inclusive; default: every frame of the duration
  std::vector<std::string> aovs;              // subset of depth, normal, albedo, id (in the EXR)
  // Motion blur: the shutter opens and closes at these fractions of a frame around the
  // frame's time (e.g. -0.25, 0.25: a 180-degree shutter); equal (0, 0 by default): off.
  double shutter_open = 0.0, shutter_close = 0.0;
  int motion_steps = 3;  // Embree time steps of moving geometry across the shutter, [2, 129]
  // Portable checksums (app/device_config.h): Embree's kernels pinned to SSE2, so frames are the
  // same bits on every x86-64 CPU. Also --portable.
  bool portable = false;
  // The most frames the shot may plan (its duration x fps, and its frame range), a guard
  // against typos such as a duration of 1e9 s; check_frame_budget enforces it.
  int max_frames = kDefaultMaxFrames;
};

// Checks an AOV list (output.aovs, or --aovs depth,normal): the names in order. Throws
// InputError naming `file` and `where` when a name is unknown or repeated.
std::vector<std::string> parse_aov_names(const std::vector<std::string>& names, const std::string& file, const std::string& where);

struct Shot {
  std::string source;  // file the shot came from, or "<builtin:default>"
  SceneRef scene;
  animation::RigSpec camera;
  OutputSpec output;
  std::vector<DeformEntry> deform;  // in file order (see deform_parse.h)
  double duration = 1.0;  // seconds, from the camera's timing (derived for key_times / speed)

  // Frames of the duration: ceil(duration * fps) (at least 1).
  int frame_count() const;
  int first_frame() const;
  int last_frame() const;
  // Time of frame f in seconds: f / fps.
  double frame_time(int frame) const { return frame / output.fps; }
  bool motion_blur() const { return output.shutter_close > output.shutter_open; }
  // Embree time steps for moving geometry (renderer::SceneDesc::motion_steps): 1 without motion blur.
  int geometry_steps() const { return motion_blur() ? output.motion_steps : 1; }
  // Time in seconds at shutter fraction s in [0, 1] of frame f (frame_time without motion blur).
  double shutter_time(int frame, double s) const {
    return (frame + output.shutter_open + s * (output.shutter_close - output.shutter_open)) / output.fps;
  }
  // The times of the motion_steps geometry time steps of frame f (step k at s = k / (n - 1));
  // empty without motion blur.
  std::vector<double> step_times(int frame) const;
};

// Throws InputError (naming the shot's source) when the frames the shot plans, ceil(duration x
// fps) or its frame range, exceed output.max_frames. parse_shot calls it; callers that change
// fps or the range afterwards (command-line overrides) call it again.
void check_frame_budget(const Shot& shot);

// A toric path: throws InputError when theta leaves the arc (0, 2 (180 - alpha)), which would
// pin the camera to a subject: with "alpha": "screen", at "/camera/path/keys/i/1" when key i's
// theta is not below 2 (180 - alpha) for the alpha the screen positions give there at the
// image's aspect (camera.aspect); else at "/camera/path/keys", naming the times, where
// interpolation between keys overshoots (sampled 240 times a second, 256 to 65536 times).
// parse_shot calls it; a caller that changes the resolution afterwards calls it again.
void check_toric_arc(const Shot& shot);

// Reads and validates a shot file. Throws InputError (file, JSON pointer, expectation) for
// unreadable files, malformed JSON (with line and column) and every rule above.
Shot load_shot(const std::filesystem::path& path);

// Same, from text; `file` names the source in messages, `base_dir` resolves relative paths.
Shot parse_shot(const std::string& text, const std::string& file, const std::filesystem::path& base_dir);

// The built-in default shot: a 4 s, 24 fps, 640x360 flight through the built-in "city" scene on
// a centripetal Catmull-Rom path with sine ease-in/ease-out, keeping the central dome framed.
Shot default_shot();

// For a shot with scene.use_camera: replaces shot.camera by a still camera at that glTF camera
// node (position, orientation, vertical fov, or an orthographic camera's 2 x ymag view
// height), keeping the shot's duration. Throws InputError when no camera has that name.
// An animated camera node (animator given and animating it) is sampled at every frame time of
// the shot's duration (RigSpec::samples), so poses are exact at frame times.
void use_scene_camera(Shot& shot, const std::vector<GltfCamera>& cameras, const SceneAnimator* animator = nullptr);

// "Just show me my model": a shot that flies once around an already loaded glTF scene in 6 s
// at constant speed, on a circle at 20 degrees elevation around the centre of its bounds, far
// enough that the bounding sphere fits the frame (any scale), looking at that centre with world
// up. Output to out/<file stem>/.
Shot model_shot(const std::filesystem::path& model, const glm::dvec3& bounds_min, const glm::dvec3& bounds_max);

// The renderer's camera for a pose (pinhole, or orthographic when pose.ortho_height > 0) at
// width x height pixels, or at the shot's output resolution.
renderer::Camera pose_camera(const animation::Pose& pose, int width, int height);
renderer::Camera shot_camera(const Shot& shot, const animation::Pose& pose);
// Motion blur of frame `frame`: the camera at shutter fraction s in [0, 1], from rig.pose at
// that exact time (Shot::shutter_time), width x height pixels; for RenderSettings::camera_at.
// An empty function without motion blur. `rig` must outlive the function (it is thread-safe).
std::function<renderer::Camera(float)> shutter_camera(const Shot& shot, const animation::CameraRig& rig, int frame, int width, int height);

// Replaces the run of '#' in `pattern` by the zero-padded frame number ("frame.####.exr", 7 ->
// "frame.0007.exr"); numbers wider than the run are written in full.
std::string frame_file_name(const std::string& pattern, int frame);

}  // namespace scenes
