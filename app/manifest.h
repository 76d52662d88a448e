// app/manifest.h: manifest.json, the record of a shot's rendered frames in an output directory.
//
//   app::Manifest m{.program = "flythrough 0.1.0", .shot_hash = hash, .recipe = recipe};
//   app::record_frame(dir, m, entry, /*overwrite=*/false);   // lock, read, merge, atomic write
//
// One file per output directory, shared by every process that renders into it (shards on one
// or many machines): each update takes an exclusive flock(2) on DIR/.manifest.json.lock, reads
// the current manifest, merges, writes it to a temporary, fsyncs and renames it into place, so
// concurrent writers never lose each other's frames and readers never see a partial file.
// Format (JSON, keys as below; frames sorted by number):
//   {"format": "flythrough-manifest", "version": 1, "program": "flythrough X.Y.Z",
//    "checksum": "flythrough-frame-checksum/1 sha256", "shot_hash": HEX,
//    "render": {"shot": PATH | null, "name": PATTERN, "resolution": [W, H], "spp": N,
//               "integrator": NAME, "fps": X, "aovs": [NAME, ...]},
//    "planned": [F, ...],
//    "frames": [{"frame": F, "file": NAME, "checksum": HEX, "render_s": S, "samples": N,
//                "rays": N, "host": NAME}, ...]}
// "planned" is every frame some render of this shot set out to produce (each shard records the
// whole range and step it is a part of; merged as a union), so `verify` can name frames that
// were planned but never recorded (optional when read: older manifests have none).
// render.shot is relative to the manifest's directory (null: the built-in default shot).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <optional>
#include <string>
#include <vector>

namespace app {

// How to render the frames again (flythrough verify): the shot and the effective output values.
struct RenderRecipe {
  std::optional<std::string> shot;  // relative to the manifest's directory; nullopt: default shot
  std::string name = "frame.####.exr";
  int width = 0, height = 0, spp = 0;
  std::string integrator;
  double fps = 0.0;
  std::vector<std::string> aovs;
};

struct ManifestFrame {
  int frame = 0;
  std::string file;      // name inside the manifest's directory
  std::string checksum;  // renderer::file_checksum of the file as written
  double render_s = 0.0;
  std::uint64_t samples = 0;  // camera samples
  std::uint64_t rays = 0;     // every ray traced
  std::string host;
};

struct Manifest {
  std::string program;
  std::string shot_hash;
  RenderRecipe recipe{};
  std::set<int> planned{};
  std::map<int, ManifestFrame> frames;
};

inline constexpr const char* kManifestName = "manifest.json";

// Reads DIR/manifest.json (nullopt when there is none). Throws scenes::InputError naming the
// file and JSON pointer when it is not a valid manifest.
std::optional<Manifest> read_manifest_file(const std::filesystem::path& file);
std::optional<Manifest> read_manifest(const std::filesystem::path& dir);
std::string manifest_json(const Manifest& m);  // the text written (pretty-printed, newline-terminated)

// Exclusive lock on DIR/.manifest.json.lock for the object's lifetime. Throws renderer::Error
// (naming the directory) when the lock file cannot be created, e.g. a read-only directory.
class ManifestLock {
 public:
  explicit ManifestLock(const std::filesystem::path& dir);
  ~ManifestLock();
  ManifestLock(const ManifestLock&) = delete;
  ManifestLock& operator=(const ManifestLock&) = delete;

 private:
  int fd_ = -1;
};

// Under the lock: the manifest in `dir` if it belongs to the same shot (nullopt when there is
// none). When it records a different shot_hash: throws renderer::Error explaining the conflict
// unless `overwrite`, in which case nullopt (its frames will be dropped from the manifest).
std::optional<Manifest> check_manifest(const std::filesystem::path& dir, const std::string& shot_hash, bool overwrite);

// Under the lock: merges `frame` into the directory's manifest (replacing an entry with the same
// number) with `header`'s program, shot hash and recipe, and writes it atomically. A manifest of a
// different shot is replaced when `overwrite`, else renderer::Error as in check_manifest.
void record_frame(const std::filesystem::path& dir, const Manifest& header, const ManifestFrame& frame, bool overwrite);

}  // namespace app
