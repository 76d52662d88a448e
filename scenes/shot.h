// scenes/shot.h: a shot = scene + camera rig + output settings, from a JSON shot file.
//
//   scenes::Shot shot = scenes::load_shot("shots/city.json");   // throws scenes::InputError
//   animation::CameraRig rig(shot.camera);
//   for (int f = shot.first_frame(); f <= shot.last_frame(); ++f) rig.pose(shot.frame_time(f));
//
// The keys and their meaning are fixed by docs/shot-format.md. This version accepts:
//   scene.builtin;
//   camera.path {type linear | catmull-rom | kochanek-bartels | bspline | bezier, points, alpha,
//     tcb, interpolate, closed, arc_length {method newton | table-u | table-s | polyline,
//     tolerance, table_size}};
//   camera.timing {duration, ease, ease_in, ease_out} | {key_times} | {speed, duration};
//   camera.look {mode focus + target | tangent}; camera.up {mode world + vector}; camera.fov_y;
//   output {dir, name, fps, resolution, spp, integrator, frames, aovs}.
// Validation rules (each violation is an InputError naming the JSON pointer):
//   - the document and every block are objects; unknown keys are errors (with a suggestion);
//     keys that shot-format.md defines but this version does not support yet are errors that
//     say so, never silently ignored; numbers must be finite;
//   - points: [x, y, z] each; linear, catmull-rom, kochanek-bartels, interpolating bspline: >= 2;
//     approximating bspline: >= 4 (closed >= 3); bezier: 3k + 1 (closed 3k), k >= 1;
//     alpha in [0, 1]; tcb: one [t, c, b] per point, each in [-1, 1];
//     arc_length.tolerance in [1e-15, 1e-2], table_size in [2, 65536];
//   - timing, exactly one of: duration > 0 with ease_in, ease_out >= 0, ease_in + ease_out <=
//     duration; key_times: one per point (bezier: per on-curve point; closed: one more for the
//     return), finite, >= 0, strictly increasing, not with an approximating bspline; speed: [t, v]
//     keys, t >= 0 strictly increasing, v >= 0, optional duration > 0;
//   - fov_y in (0, 180) degrees; up vector non-zero;
//   - output: fps in (0, 1000]; resolution [w, h] each in [1, 16384]; spp in [1, 65536];
//     name contains one run of '#' and ends in ".exr"; frames [first, last] with first <= last;
//     integrator "direct"; aovs empty.
// Relative paths (output.dir) are relative to the shot file's folder.
#pragma once

#include "animation/camera_rig.h"

#include <filesystem>
#include <optional>
#include <string>
#include <utility>

namespace scenes {

struct SceneRef {
  std::string builtin = "city";  // name of a built-in scene (see builtin_scenes.h)
};

struct OutputSpec {
  std::filesystem::path dir = "out/default";
  std::string name = "frame.####.exr";
  double fps = 24.0;
  int width = 640;
  int height = 360;
  int spp = 4;
  std::string integrator = "direct";
  std::optional<std::pair<int, int>> frames;  // inclusive; default: every frame of the duration
};

struct Shot {
  std::string source;  // file the shot came from, or "<builtin:default>"
  SceneRef scene;
  animation::RigSpec camera;
  OutputSpec output;
  double duration = 1.0;  // seconds, from the camera's timing (derived for key_times / speed)

  // Frames of the duration: ceil(duration * fps) (at least 1).
  int frame_count() const;
  int first_frame() const;
  int last_frame() const;
  // Time of frame f in seconds: f / fps.
  double frame_time(int frame) const { return frame / output.fps; }
};

// Reads and validates a shot file. Throws InputError (file, JSON pointer, expectation) for
// unreadable files, malformed JSON (with line and column) and every rule above.
Shot load_shot(const std::filesystem::path& path);

// Same, from text; `file` names the source in messages, `base_dir` resolves relative paths.
Shot parse_shot(const std::string& text, const std::string& file, const std::filesystem::path& base_dir);

// The built-in default shot: a 4 s, 24 fps, 640x360 flight through the built-in "city" scene on
// a centripetal Catmull-Rom path with sine ease-in/ease-out, keeping the central dome framed.
Shot default_shot();

// Replaces the run of '#' in `pattern` by the zero-padded frame number ("frame.####.exr", 7 ->
// "frame.0007.exr"); numbers wider than the run are written in full.
std::string frame_file_name(const std::string& pattern, int frame);

}  // namespace scenes
