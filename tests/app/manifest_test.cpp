// Unit tests of the manifest (format, merge, conflicts, concurrent writers) and the shot hash.
#include "app/manifest.h"
#include "app/shot_hash.h"
#include "renderer/error.h"
#include "scenes/error.h"
#include "scenes/shot.h"

#include "tests/scratch.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <set>

namespace app {
namespace {

namespace fs = std::filesystem;

using test_support::fresh_dir;

Manifest header(const std::string& hash) {
  Manifest m;
  m.program = "flythrough test";
  m.shot_hash = hash;
  m.recipe = {.shot = "../shot.json", .name = "f.####.exr", .width = 32, .height = 18, .spp = 2, .integrator = "preview", .fps = 24.0, .aovs = {"depth"}};
  return m;
}

ManifestFrame entry(int f) {
  return {.frame = f, .file = "f." + std::to_string(f) + ".exr", .checksum = std::string(64, 'a'), .render_s = 0.5,
          .samples = 100, .rays = 200, .host = "here"};
}

}  // namespace

TEST(Manifest, RoundTripsAndMergesFrames) {
  const fs::path d = fresh_dir("merge");
  EXPECT_FALSE(read_manifest(d));
  record_frame(d, header("h1"), entry(2), false);
  record_frame(d, header("h1"), entry(0), false);
  ManifestFrame again = entry(2);
  again.checksum = std::string(64, 'b');
  record_frame(d, header("h1"), again, false);
  const std::optional<Manifest> m = read_manifest(d);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->shot_hash, "h1");
  ASSERT_EQ(m->frames.size(), 2u);
  EXPECT_EQ(m->frames.at(2).checksum, std::string(64, 'b'));
  EXPECT_EQ(m->frames.at(0).file, "f.0.exr");
  EXPECT_EQ(m->frames.at(0).rays, 200u);
  EXPECT_EQ(m->recipe.shot, "../shot.json");
  EXPECT_EQ(m->recipe.aovs, std::vector<std::string>{"depth"});
  EXPECT_EQ(manifest_json(*m), manifest_json([&] { Manifest x = header("h1"); x.frames = m->frames; return x; }()));
  fs::remove_all(d);
}

TEST(Manifest, AnotherShotsFramesAreRefusedUnlessOverwrite) {
  const fs::path d = fresh_dir("conflict");
  record_frame(d, header("aaaa"), entry(0), false);
  record_frame(d, header("aaaa"), entry(1), false);
  EXPECT_TRUE(check_manifest(d, "aaaa", false));
  try {
    check_manifest(d, "bbbb", false);
    ADD_FAILURE() << "no conflict reported";
  } catch (const renderer::Error& e) {
    EXPECT_NE(std::string(e.what()).find("another shot"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--overwrite"), std::string::npos) << e.what();
  }
  EXPECT_THROW(record_frame(d, header("bbbb"), entry(5), false), renderer::Error);
  EXPECT_EQ(read_manifest(d)->frames.size(), 2u);  // untouched
  EXPECT_FALSE(check_manifest(d, "bbbb", true));
  record_frame(d, header("bbbb"), entry(5), true);
  const std::optional<Manifest> m = read_manifest(d);
  EXPECT_EQ(m->shot_hash, "bbbb");
  ASSERT_EQ(m->frames.size(), 1u);  // the other shot's entries are gone
  EXPECT_EQ(m->frames.begin()->first, 5);
  fs::remove_all(d);
}

TEST(Manifest, ConcurrentWritersLoseNoFrame) {
  const fs::path d = fresh_dir("concurrent");
  constexpr int kProcesses = 4, kFrames = 15;
  std::vector<pid_t> children;
  for (int p = 0; p < kProcesses; ++p) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      int code = 0;
      try {
        for (int i = 0; i < kFrames; ++i) record_frame(d, header("h"), entry(i * kProcesses + p), false);
      } catch (...) {
        code = 1;
      }
      ::_exit(code);
    }
    children.push_back(pid);
  }
  for (const pid_t pid : children) {
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  const std::optional<Manifest> m = read_manifest(d);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->frames.size(), static_cast<std::size_t>(kProcesses * kFrames));
  // Only the manifest, its journal and its lock file remain: no temporaries. Merged, the
  // manifest alone holds every frame.
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(d)) names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"manifest.json", ".manifest.json.lock", ".manifest.json.journal"}));
  merge_journal(d);
  fs::remove(d / ".manifest.json.journal");
  EXPECT_EQ(read_manifest(d)->frames.size(), static_cast<std::size_t>(kProcesses * kFrames));
  fs::remove_all(d);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

long lines(const fs::path& p) {
  const std::string s = slurp(p);
  return static_cast<long>(std::count(s.begin(), s.end(), '\n'));
}

TEST(Manifest, FramesAreAppendedToAJournalNotRewritten) {
  // After the claim, recording a frame appends one line: manifest.json is not rewritten (same
  // inode, same bytes) however many frames are recorded; readers see them all; merging folds
  // them into manifest.json and starts the journal anew.
  const fs::path d = fresh_dir("journal");
  ASSERT_FALSE(claim_manifest(d, header("h"), false));
  const std::string claimed = slurp(d / "manifest.json");
  struct stat before {};
  ASSERT_EQ(::stat((d / "manifest.json").c_str(), &before), 0);
  for (int i = 0; i < 100; ++i) record_frame(d, header("h"), entry(i), false);
  struct stat after {};
  ASSERT_EQ(::stat((d / "manifest.json").c_str(), &after), 0);
  EXPECT_EQ(after.st_ino, before.st_ino);
  EXPECT_EQ(slurp(d / "manifest.json"), claimed);
  EXPECT_EQ(lines(d / ".manifest.json.journal"), 101);
  EXPECT_EQ(read_manifest(d)->frames.size(), 100u);
  merge_journal(d);
  EXPECT_EQ(lines(d / ".manifest.json.journal"), 1);
  fs::remove(d / ".manifest.json.journal");
  EXPECT_EQ(read_manifest(d)->frames.size(), 100u);  // manifest.json alone
  // A later claim by the same shot keeps them; by another shot it is refused.
  EXPECT_EQ(claim_manifest(d, header("h"), false)->frames.size(), 100u);
  EXPECT_THROW(claim_manifest(d, header("other"), false), renderer::Error);
  fs::remove_all(d);
}

TEST(Manifest, ALineTornByACrashIsSkippedAndTheNextRecordSurvives) {
  const fs::path d = fresh_dir("torn");
  record_frame(d, header("h"), entry(0), false);
  std::ofstream(d / ".manifest.json.journal", std::ios::app) << R"({"frame": {"frame": 1, "file": "f.1.e)";  // killed mid-write
  EXPECT_EQ(read_manifest(d)->frames.size(), 1u);
  record_frame(d, header("h"), entry(2), false);  // starts on a new line
  const std::optional<Manifest> m = read_manifest(d);
  ASSERT_EQ(m->frames.size(), 2u);
  EXPECT_TRUE(m->frames.count(0) && m->frames.count(2));
  // A journal of another shot (a stale one) is not applied.
  std::ofstream(d / ".manifest.json.journal") << R"({"journal": "flythrough-manifest", "shot_hash": "zz"})" "\n"
                                              << R"({"frame": {"frame": 9, "file": "f.9.exr", "checksum": "c", "render_s": 1, "samples": 1, "rays": 1, "host": "x"}})" "\n";
  EXPECT_EQ(read_manifest(d)->frames.size(), 0u);  // manifest.json had only the claim
  // manifest.json removed behind the journal's back: the next record claims again, so the
  // frame is not left in a journal no reader applies.
  fs::remove(d / "manifest.json");
  record_frame(d, header("zz"), entry(4), false);
  ASSERT_TRUE(read_manifest(d));
  EXPECT_EQ(read_manifest(d)->frames.count(4), 1u);
  fs::remove_all(d);
}

TEST(Manifest, MalformedManifestsNameTheProblem) {
  const fs::path d = fresh_dir("malformed");
  auto message = [&](const std::string& text) -> std::string {
    std::ofstream(d / "manifest.json") << text;
    try {
      read_manifest(d);
    } catch (const scenes::InputError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(message("{").find("not valid JSON"), std::string::npos);
  EXPECT_NE(message("{\"format\": \"x\"}").find("/format"), std::string::npos);
  std::string good = manifest_json([] { Manifest m = header("h"); m.frames[0] = entry(0); return m; }());
  const std::string bad = good.replace(good.find("\"rays\":200"), 10, "\"rays\":\"x\"");  // one line per frame, compact
  EXPECT_NE(message(bad).find("/frames/0/rays"), std::string::npos) << message(bad);
  fs::remove_all(d);
}

TEST(ManifestLock, AnUnwritableDirectoryIsAClearError) {
  // A directory that cannot hold files even for root: a path below a regular file.
  const fs::path d = fresh_dir("lock");
  std::ofstream(d / "plain") << "x";
  try {
    ManifestLock lock(d / "plain");
    ADD_FAILURE() << "no error";
  } catch (const renderer::Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write in the output directory"), std::string::npos) << e.what();
  }
  fs::remove_all(d);
}

}  // namespace app
