// app/manifest.h: manifest.json, the record of a shot's rendered frames in an output directory.
//
//   app::Manifest m{.program = "flythrough 0.1.0", .shot_hash = hash, .recipe = recipe};
//   app::claim_manifest(dir, m, /*overwrite=*/false);  // before any frame: refuses another shot's directory
//   app::record_frame(dir, m, entry, false);           // O(1): one fsync'ed line in the journal
//   app::merge_journal(dir);                           // at the end: manifest.json holds every frame
//
// One manifest per output directory, shared by every process that renders into it (shards on
// one or many machines). Every operation takes an exclusive flock(2) on DIR/.manifest.json.lock.
// manifest.json is only ever replaced whole (temporary, fsync, rename), so readers never see a
// partial file. Frames are recorded in an append-only journal, DIR/.manifest.json.journal: its
// first line claims the directory for a shot hash, each further line is one frame entry,
// appended and fdatasync'ed before record_frame returns, so recording costs the same for the
// 10,000th frame as for the first, and a crash loses no recorded frame (a line torn by a crash
// was never acknowledged and is skipped). Reading a manifest applies its journal (later lines
// win); claim_manifest and merge_journal fold the journal into manifest.json and start it anew.
// Format (JSON, keys as below; frames sorted by number):
//   {"format": "flythrough-manifest", "version": 1, "program": "flythrough X.Y.Z",
//    "checksum": "flythrough-frame-checksum/1 sha256", "shot_hash": HEX,
//    "render": {"shot": PATH | null, "name": PATTERN, "resolution": [W, H], "spp": N,
//               "integrator": NAME, "fps": X, "aovs": [NAME, ...], "portable": BOOL},
//    "planned": [F, ...],
//    "frames": [{"frame": F, "file": NAME, "checksum": HEX, "render_s": S, "samples": N,
//                "rays": N, "host": NAME, "isa": ISA, "cpu": MODEL,
//                "summary": {"size": [W, H], "mean": {CHANNEL: X, ...},
//                            "thumbnail": {"size": [W, H], "channels": [...], "values": [...]}}}, ...]}
// (summary values as float; older manifests lack isa, cpu and summary).
// "planned" is every frame some render of this shot set out to produce (each shard records the
// whole range and step it is a part of; merged as a union), so `verify` can name frames that
// were planned but never recorded (optional when read: older manifests have none).
// render.shot is relative to the manifest's directory (null: the built-in default shot).
#pragma once

#include "app/frame_summary.h"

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
  bool portable = false;  // rendered in portable mode (app/device_config.h); absent in older manifests: false
};

struct ManifestFrame {
  int frame = 0;
  std::string file;      // name inside the manifest's directory
  std::string checksum;  // renderer::file_checksum of the file as written
  double render_s = 0.0;
  std::uint64_t samples = 0;  // camera samples
  std::uint64_t rays = 0;     // every ray traced
  std::string host;
  std::string isa{};  // Embree kernel ISA that rendered it (sse2 ... avx512); "" in older manifests
  std::string cpu{};  // the CPU model that rendered it; "" in older manifests
  std::optional<FrameSummary> summary{};  // means and thumbnail (frame_summary.h); older manifests: none
};

struct Manifest {
  std::string program;
  std::string shot_hash;
  RenderRecipe recipe{};
  std::set<int> planned{};
  std::map<int, ManifestFrame> frames;
};

inline constexpr const char* kManifestName = "manifest.json";

// Reads DIR/manifest.json with its journal applied (nullopt when there is none); read-only.
// Throws scenes::InputError naming the file and JSON pointer when it is not a valid manifest.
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

// Under the lock: claims the directory for header's shot: the manifest (journal folded in) is
// rewritten with header's program, recipe and planned frames (planned merged as a union) and a
// new journal claims it. Returns the frames recorded before for the same shot (nullopt when
// none). Another shot's manifest: renderer::Error as in check_manifest, or replaced (its frames
// dropped) when `overwrite`. Also removes the temporaries killed renders of this host left
// (renderer::remove_stale_temporaries).
std::optional<Manifest> claim_manifest(const std::filesystem::path& dir, const Manifest& header, bool overwrite);

// Under the lock: records `frame` (replacing an entry with the same number) by appending it to
// the journal. When the journal does not claim the directory for header's shot (the first
// record, or another shot's frames) or manifest.json is gone, claims it first as
// claim_manifest does.
void record_frame(const std::filesystem::path& dir, const Manifest& header, const ManifestFrame& frame, bool overwrite);

// Under the lock: folds the journal into manifest.json (written atomically) and starts a new
// journal for the same shot. No manifest: nothing to do.
void merge_journal(const std::filesystem::path& dir);

}  // namespace app
