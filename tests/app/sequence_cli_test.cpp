// End-to-end tests of robust sequence rendering: checksums, manifest, verify, bit-identity over
// threads / tiles / ranges / shards / runs, interruption and resume, overwrite policy, write
// failures, and the Slurm scripts run with local processes.
#include "tests/app/cli_support.h"
#include "renderer/frame_checksum.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;

using cli_support::Result;
using cli_support::slurp;

std::string q(const fs::path& p) { return cli_support::shell_quote(p.string()); }

class Sequence : public cli_support::CliTest {
 protected:
  Sequence() : CliTest("seq") {}
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_ / "ro", fs::perms::owner_all, ec);
    CliTest::TearDown();
  }

  // A shot of `frames` frames at 24 fps through the Duck model (fast to load).
  fs::path write_shot(const std::string& name, int frames, const std::string& output) const {
    const fs::path p = dir_ / name;
    std::ofstream(p) << R"({"scene": {"gltf": ")" << FLYTHROUGH_SOURCE_DIR << R"(/../shared/gltf/Duck/Duck.glb"},
 "camera": {"path": {"points": [[0, 1, 4], [3, 1.5, 2], [4, 2, -1]]}, "timing": {"duration": )"
                     << frames / 24.0 << R"(},
            "look": {"mode": "focus", "target": [0, 0.8, 0]}},
 "output": {"frames": [0, )" << frames - 1 << "], " << output.substr(1) << "}";
    return p;
  }

  // FILE -> CHECKSUM of the directory's *.exr files, keyed by file name (computed in this process:
  // one test checks that `flythrough checksum` prints the same).
  std::map<std::string, std::string> checksums(const fs::path& d) const {
    std::map<std::string, std::string> out;
    for (const auto& e : fs::directory_iterator(d)) {
      if (e.path().extension() != ".exr" || e.path().filename().string()[0] == '.') continue;
      out[e.path().filename().string()] = renderer::file_checksum(e.path());
    }
    return out;
  }
  std::map<std::string, std::string> cli_checksums(const fs::path& d) const {
    const Result r = sh("\"$F\" checksum " + q(d));
    EXPECT_EQ(r.code, 0) << r.err;
    std::map<std::string, std::string> out;
    std::istringstream in(r.out);
    std::string file, sum;
    while (in >> file >> sum) out[fs::path(file).filename().string()] = sum;
    return out;
  }

  // Final-name files and hidden temporaries in a directory.
  std::set<std::string> names(const fs::path& d) const {
    std::set<std::string> n;
    for (const auto& e : fs::directory_iterator(d)) n.insert(e.path().filename().string());
    return n;
  }
};

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A frame's "checksum" entry from manifest.json text, by file name.
std::map<std::string, std::string> manifest_checksums(const std::string& json) {
  std::map<std::string, std::string> out;
  const std::regex entry(R"re("checksum":\s*"([0-9a-f]{64})",\s*(?:"cpu":\s*"[^"]*",\s*)?"file":\s*"([^"]+)")re");
  for (auto it = std::sregex_iterator(json.begin(), json.end(), entry); it != std::sregex_iterator(); ++it) {
    out[(*it)[2]] = (*it)[1];
  }
  return out;
}

}  // namespace

TEST_F(Sequence, ChecksumPrintsOneLinePerFrameAndFlagsUnreadableFiles) {
  const fs::path shot = write_shot("s.json", 3, R"({"dir": "o", "resolution": [32, 18], "spp": 1, "integrator": "preview"})");
  ASSERT_EQ(sh("\"$F\" render s.json -q --no-contact-sheet").code, 0);
  const Result all = sh("\"$F\" checksum o");
  ASSERT_EQ(all.code, 0) << all.err;
  EXPECT_TRUE(std::regex_match(all.out, std::regex("(o/frame\\.000[0-2]\\.exr  [0-9a-f]{64}\n){3}"))) << all.out;
  const Result one = sh("\"$F\" checksum o/frame.0001.exr");
  EXPECT_EQ(one.out, all.out.substr(all.out.find("o/frame.0001.exr"), one.out.size()));
  // The checksums are the manifest's.
  const std::map<std::string, std::string> listed = cli_checksums(dir_ / "o");
  EXPECT_EQ(listed, checksums(dir_ / "o"));
  EXPECT_EQ(manifest_checksums(slurp(dir_ / "o" / "manifest.json")), listed);
  std::ofstream(dir_ / "o" / "junk.exr") << "not an image";
  const Result bad = sh("\"$F\" checksum o");
  EXPECT_EQ(bad.code, 1);
  EXPECT_EQ(count_of(bad.out, "\n"), 3u);
  EXPECT_NE(bad.err.find("junk.exr"), std::string::npos) << bad.err;
}

// The guarantees users put in CI: thread counts 1, 2 and all; tile sizes; frames 0-9 at once,
// one by one, with a step, and as concurrent shards into one directory; repeated runs.
TEST_F(Sequence, FramesAreBitIdenticalForThreadsTilesRangesShardsAndRuns) {
  write_shot("s.json", 10, R"({"dir": "all", "resolution": [32, 18], "spp": 2, "integrator": "direct"})");
  ASSERT_EQ(sh("\"$F\" render s.json -q").code, 0);
  const std::map<std::string, std::string> ref = checksums(dir_ / "all");
  ASSERT_EQ(ref.size(), 10u);
  EXPECT_NE(ref.at("frame.0000.exr"), ref.at("frame.0009.exr"));  // the camera moves
  const Result runs = sh(
      "\"$F\" render s.json -q --out again && \"$F\" render s.json -q --threads 1 --out t1 && "
      "\"$F\" render s.json -q --threads 2 --tile-size 8 --out t2 && "
      "for i in 0 1 2 3 4 5 6 7 8 9; do \"$F\" render s.json -q --frames $i --out single || exit 1; done && "
      "\"$F\" render s.json -q --step 3 --out step3 && "
      "{ for i in 0 1 2; do \"$F\" render s.json -q --shard $i/3 --threads 1 --out shards & done; wait; }");
  ASSERT_EQ(runs.code, 0) << runs.err;
  for (const char* d : {"again", "t1", "t2", "single", "shards"}) EXPECT_EQ(checksums(dir_ / d), ref) << d;
  const std::map<std::string, std::string> step = checksums(dir_ / "step3");
  EXPECT_EQ(step.size(), 4u);
  for (const auto& [file, sum] : step) EXPECT_EQ(sum, ref.at(file)) << file;
  // The shards merged into one manifest with every frame; verify agrees.
  EXPECT_EQ(manifest_checksums(slurp(dir_ / "shards" / "manifest.json")), ref);
  EXPECT_FALSE(fs::exists(dir_ / "shards" / "contact_sheet.png"));  // a shard sees only its part
  const Result v = sh("\"$F\" verify shards/manifest.json");
  EXPECT_EQ(v.code, 0) << v.out << v.err;
  EXPECT_EQ(count_of(v.out, "  OK\n"), 10u) << v.out;
}

// SIGTERM / SIGINT during a render: the process finishes the frame in flight and exits 143 / 130,
// leaving only complete frames; --resume then gives exactly an uninterrupted render's frames.
TEST_F(Sequence, InterruptLeavesOnlyCompleteFramesAndResumeMatchesAnUninterruptedRender) {
  write_shot("s.json", 16, R"({"dir": "o", "resolution": [320, 180], "spp": 4, "integrator": "path"})");
  for (const int sig : {SIGTERM, SIGINT}) {
    const fs::path out = dir_ / (sig == SIGTERM ? "term" : "int");
    const std::string exe = FLYTHROUGH_EXE, shot = (dir_ / "s.json").string(), outs = out.string();
    std::vector<std::string> args = {exe, "render", shot, "--threads", "1", "-q", "--out", outs};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    ASSERT_EQ(::posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ), 0);
    // Wait for the first recorded frame (the journal's second line: its first claims the
    // directory), then signal.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    auto recorded_lines = [&] {
      const std::string j = slurp(out / ".manifest.json.journal");
      return std::count(j.begin(), j.end(), '\n');
    };
    while (recorded_lines() < 2 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_EQ(::kill(pid, sig), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
    // Only final frames, the manifest, its journal and its lock: no temporaries, and every frame
    // complete (checksum as recorded; the journal was merged into manifest.json on the way out).
    const std::map<std::string, std::string> on_disk = checksums(out);
    const std::map<std::string, std::string> recorded = manifest_checksums(slurp(out / "manifest.json"));
    EXPECT_GE(on_disk.size(), 1u);
    EXPECT_LT(on_disk.size(), 16u) << "the render finished before the signal: make frames slower";
    EXPECT_EQ(on_disk, recorded);
    for (const std::string& n : names(out)) {
      EXPECT_TRUE(n == "manifest.json" || n == ".manifest.json.lock" || n == ".manifest.json.journal" || on_disk.count(n)) << n;
    }
  }
  // Resume the SIGTERM'd render; compare with a render that was never interrupted.
  const Result resumed = sh("\"$F\" render s.json --threads 1 -q --resume --out term");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_TRUE(std::regex_search(resumed.out, std::regex("[0-9]+ complete frames? kept \\(--resume\\)"))) << resumed.out;
  ASSERT_EQ(sh("\"$F\" render s.json -q --out whole").code, 0);
  const std::map<std::string, std::string> whole = checksums(dir_ / "whole");
  EXPECT_EQ(whole.size(), 16u);
  EXPECT_EQ(checksums(dir_ / "term"), whole);
  EXPECT_EQ(manifest_checksums(slurp(dir_ / "term" / "manifest.json")), whole);
}

TEST_F(Sequence, TwoShotsStartedIntoOneDirectoryAtOnceLeaveOnlyTheWinnersFrames) {
  // Both start together; each claims the directory (under its lock) before it builds or writes
  // anything, so the second to claim is refused with nothing written, and the directory holds
  // the winner's frames exactly as its manifest records them.
  write_shot("a.json", 6, R"({"dir": "o", "resolution": [96, 54], "spp": 1, "integrator": "direct"})");
  write_shot("b.json", 6, R"({"dir": "o", "resolution": [96, 54], "spp": 2, "integrator": "direct"})");  // as slow: a real race
  auto spawn = [&](const std::string& shot) {
    const std::string exe = FLYTHROUGH_EXE;
    std::vector<std::string> args = {exe, "render", (dir_ / shot).string(), "-q", "--no-contact-sheet"};
    std::vector<char*> argv;
    for (std::string& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    ::posix_spawn_file_actions_init(&actions);
    ::posix_spawn_file_actions_addchdir_np(&actions, dir_.c_str());
    ::posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    pid_t pid = 0;
    EXPECT_EQ(::posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ), 0);
    ::posix_spawn_file_actions_destroy(&actions);
    return pid;
  };
  for (int trial = 0; trial < 4; ++trial) {  // claims checked only at the first record lost 2 of 4 trials
    fs::remove_all(dir_ / "o");
    const pid_t a = spawn("a.json"), b = spawn("b.json");
    int sa = 0, sb = 0;
    ASSERT_EQ(::waitpid(a, &sa, 0), a);
    ASSERT_EQ(::waitpid(b, &sb, 0), b);
    ASSERT_TRUE(WIFEXITED(sa) && WIFEXITED(sb));
    EXPECT_EQ(WEXITSTATUS(sa) + WEXITSTATUS(sb), 1) << "exactly one of them is refused (exit 1)";
    const std::map<std::string, std::string> on_disk = checksums(dir_ / "o");
    EXPECT_EQ(on_disk.size(), 6u);
    EXPECT_EQ(manifest_checksums(slurp(dir_ / "o" / "manifest.json")), on_disk) << "trial " << trial;
    EXPECT_EQ(sh("\"$F\" verify --files o/manifest.json").code, 0);
  }
}

TEST_F(Sequence, ResumeRendersAgainFramesThatAreDamagedOrMissing) {
  write_shot("s.json", 4, R"({"dir": "o", "resolution": [32, 18], "spp": 1, "integrator": "preview"})");
  ASSERT_EQ(sh("\"$F\" render s.json -q --log-json log1.jsonl").code, 0);
  const std::map<std::string, std::string> ref = checksums(dir_ / "o");
  fs::resize_file(dir_ / "o" / "frame.0001.exr", 100);  // truncated
  fs::remove(dir_ / "o" / "frame.0002.exr");
  const Result r = sh("\"$F\" render s.json -q --resume --log-json log2.jsonl");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote 2 frames"), std::string::npos) << r.out;
  EXPECT_EQ(checksums(dir_ / "o"), ref);
  // Per-frame JSON lines: rendered frames with time, samples, rays and checksum; kept ones.
  const std::string log1 = slurp(dir_ / "log1.jsonl"), log2 = slurp(dir_ / "log2.jsonl");
  EXPECT_EQ(count_of(log1, "\n"), 4u);
  EXPECT_TRUE(std::regex_search(log1, std::regex(R"("frame":0,"rays":[1-9][0-9]*,"render_s":[0-9.e-]+,"samples":576,"status":"rendered","time_s")")))
      << log1;
  EXPECT_NE(log1.find("\"checksum\":\"" + ref.at("frame.0003.exr") + "\""), std::string::npos);
  EXPECT_EQ(count_of(log2, "\"status\":\"skipped\""), 2u) << log2;
  EXPECT_EQ(count_of(log2, "\"status\":\"rendered\""), 2u) << log2;
}

// #17: a manifest truncated or edited by hand blocks --resume and verify with a hint, and
// --overwrite sets it aside and starts again (it used to block all three alike).
TEST_F(Sequence, AManifestTruncatedOrEditedByHandIsSetAsideByOverwrite) {
  write_shot("s.json", 3, R"({"dir": "o", "resolution": [32, 18], "spp": 1, "integrator": "preview"})");
  ASSERT_EQ(sh("\"$F\" render s.json -q").code, 0);
  const std::map<std::string, std::string> ref = checksums(dir_ / "o");
  const std::string good = slurp(dir_ / "o" / "manifest.json");
  for (const std::string& bad : {good.substr(0, good.size() / 2), std::string("{\"format\": \"flythrough-manifest\", \"version\": 1}")}) {
    std::ofstream(dir_ / "o" / "manifest.json", std::ios::trunc) << bad;
    const Result resume = sh("\"$F\" render s.json -q --resume");
    EXPECT_EQ(resume.code, 2) << resume.err;
    EXPECT_NE(resume.err.find("pass --overwrite to set it aside as manifest.json.corrupt"), std::string::npos) << resume.err;
    EXPECT_EQ(slurp(dir_ / "o" / "manifest.json"), bad) << "left as it was";
    EXPECT_EQ(sh("\"$F\" verify o/manifest.json --files").code, 2);
    const Result again = sh("\"$F\" render s.json -q --overwrite");
    ASSERT_EQ(again.code, 0) << again.err;
    EXPECT_EQ(count_of(again.err, "set aside as"), 1u) << again.err;
    EXPECT_EQ(slurp(dir_ / "o" / "manifest.json.corrupt"), bad);
    EXPECT_EQ(checksums(dir_ / "o"), ref);
    EXPECT_EQ(manifest_checksums(slurp(dir_ / "o" / "manifest.json")), ref);
    EXPECT_EQ(sh("\"$F\" verify o/manifest.json --files").code, 0);
  }
}

// #17: kill -9 at random (seeded) moments of a sequence, and of one of two shards rendering into
// one directory: no partial file under a frame's name, manifest.json always valid, and
// --resume afterwards gives exactly the frames of an uninterrupted render, with no temporary
// of the killed process left behind.
TEST_F(Sequence, KillNineAtRandomMomentsLosesNoRecordedFrameAndResumeCompletesIt) {
  // About 0.5 s to start and 0.1 s a frame on one thread: kills land anywhere from before the
  // directory is claimed to the last frames.
  write_shot("s.json", 24, R"({"dir": "o", "resolution": [320, 180], "spp": 8, "integrator": "path"})");
  ASSERT_EQ(sh("\"$F\" render s.json -q --out whole").code, 0);
  const std::map<std::string, std::string> whole = checksums(dir_ / "whole");
  ASSERT_EQ(whole.size(), 24u);
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> delay_ms(300, 2500);
  for (int trial = 0; trial < 4; ++trial) {
    std::string out = "k";
    out += std::to_string(trial);
    const bool shards = trial % 2 == 1;  // odd trials: two shards, one of them killed
    const int wait_ms = delay_ms(rng);
    const std::string ms = std::to_string(wait_ms);
    std::string line;  // built with += (GCC 12 warns falsely on long + chains)
    for (int k = 0; k < (shards ? 2 : 1); ++k) {
      line += "\"$F\" render s.json -q --threads 1 --out ";
      line += out;
      if (shards) line += k == 0 ? " --shard 0/2" : " --shard 1/2";
      line += k == 0 ? " & a=$!; " : " & b=$!; ";
    }
    line += "sleep ";
    line += std::to_string(wait_ms / 1000.0);
    line += "; kill -9 $a; wait $a; ";
    if (shards) line += "wait $b; ";
    line += "true";
    const Result killed = sh(line);
    ASSERT_EQ(killed.code, 0) << killed.err;
    const fs::path d = dir_ / out;
    if (fs::exists(d / "manifest.json")) {
      EXPECT_TRUE(nlohmann::json::accept(slurp(d / "manifest.json"))) << "trial " << trial << " after " << ms << " ms";
    }
    // Every file under a frame's name is a complete frame of this shot (atomic rename).
    if (fs::exists(d)) {  // a kill before the claim leaves no directory at all
      for (const auto& [name, sum] : checksums(d)) EXPECT_EQ(sum, whole.at(name)) << name << ", trial " << trial << " after " << ms << " ms";
    }
    const std::size_t before = fs::exists(d) ? checksums(d).size() : 0;
    std::cout << "trial " << trial << (shards ? " (shards)" : "") << ": killed after " << ms << " ms with " << before << " of 24 frames\n";
    const Result resumed = sh("\"$F\" render s.json -q --resume --out " + out);
    ASSERT_EQ(resumed.code, 0) << resumed.err;
    EXPECT_EQ(checksums(d), whole) << "trial " << trial;
    EXPECT_EQ(manifest_checksums(slurp(d / "manifest.json")), whole) << "trial " << trial;
    for (const std::string& n : names(d)) {
      EXPECT_TRUE(n == "manifest.json" || n == ".manifest.json.lock" || n == ".manifest.json.journal" || n == "contact_sheet.png" || whole.count(n))
          << n << " left behind, trial " << trial;
    }
  }
}

// #17: a full disk (a 1 MB tmpfs, where this machine lets the test mount one) ends the render
// with one clear error; the frames before it stay complete and recorded, nothing partial sits
// under a frame's name, and manifest.json stays valid.
TEST_F(Sequence, AFullDiskIsAClearErrorAndLeavesOnlyCompleteFrames) {
  const fs::path mnt = dir_ / "small";
  fs::create_directories(mnt);
  if (sh("mount -t tmpfs -o size=1m tmpfs " + q(mnt) + " 2>/dev/null").code != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs here (needs root and mount rights); the disk-full case is not run";
  }
  write_shot("s.json", 40, R"({"dir": "o", "resolution": [256, 144], "spp": 1, "integrator": "preview", "aovs": ["depth", "normal", "albedo"]})");
  const Result full = sh("\"$F\" render s.json -q --no-contact-sheet --out " + q(mnt / "o"));
  const std::map<std::string, std::string> on_disk = checksums(mnt / "o");
  const std::string manifest = slurp(mnt / "o" / "manifest.json");
  sh("umount " + q(mnt));
  EXPECT_EQ(full.code, 1) << full.err;
  EXPECT_NE(full.err.find("No space left on device"), std::string::npos) << full.err;
  EXPECT_GE(on_disk.size(), 1u);
  EXPECT_LT(on_disk.size(), 40u) << "the disk never filled: make the frames larger";
  EXPECT_TRUE(nlohmann::json::accept(manifest));
  const std::map<std::string, std::string> recorded = manifest_checksums(manifest);
  for (const auto& [name, sum] : recorded) EXPECT_EQ(on_disk.count(name) ? on_disk.at(name) : "", sum) << name;
}

TEST_F(Sequence, AnotherShotsFramesAreNotOverwrittenUnlessAsked) {
  write_shot("a.json", 2, R"({"dir": "o", "resolution": [32, 18], "spp": 1, "integrator": "preview"})");
  write_shot("b.json", 2, R"({"dir": "o", "resolution": [32, 18], "spp": 2, "integrator": "preview"})");
  ASSERT_EQ(sh("\"$F\" render a.json -q").code, 0);
  const std::map<std::string, std::string> a = checksums(dir_ / "o");
  const std::string manifest = slurp(dir_ / "o" / "manifest.json");
  const Result refused = sh("\"$F\" render b.json -q");
  EXPECT_EQ(refused.code, 1);
  EXPECT_NE(refused.err.find("belong to another shot"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("--overwrite"), std::string::npos) << refused.err;
  EXPECT_EQ(checksums(dir_ / "o"), a);
  EXPECT_EQ(slurp(dir_ / "o" / "manifest.json"), manifest);
  // The same shot again (another range, other threads) is fine; --overwrite replaces.
  EXPECT_EQ(sh("\"$F\" render a.json -q --frames 1 --threads 1").code, 0);
  const Result replaced = sh("\"$F\" render b.json -q --overwrite");
  ASSERT_EQ(replaced.code, 0) << replaced.err;
  const std::map<std::string, std::string> b = checksums(dir_ / "o");
  EXPECT_NE(b.at("frame.0000.exr"), a.at("frame.0000.exr"));
  EXPECT_EQ(manifest_checksums(slurp(dir_ / "o" / "manifest.json")), b);
}

TEST_F(Sequence, ReadOnlyOutputDirectoryIsAClearError) {
  write_shot("s.json", 2, R"({"dir": "o", "resolution": [32, 18], "spp": 1, "integrator": "preview"})");
  // root ignores permission bits: use a directory no one can create files in.
  fs::path ro = dir_ / "ro";
  if (::geteuid() == 0) {
    ro = "/proc";
  } else {
    fs::create_directories(ro);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
  }
  const Result r = sh("\"$F\" render s.json -q --out " + q(ro));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(ro.string() + ": cannot write in the output directory"), std::string::npos) << r.err;
  EXPECT_EQ(count_of(r.err, "\n"), 1u) << r.err;
}

// A write that fails half-way (here the file-size limit, as a full disk would): a clear error,
// exit code 1, the earlier frames intact, no file under the failing frame's name, no temporary.
TEST_F(Sequence, AFailedFrameWriteKeepsEarlierFramesIntact) {
  write_shot("s.json", 4, R"({"dir": "o", "resolution": [160, 90], "spp": 1, "integrator": "preview"})");
  ASSERT_EQ(sh("\"$F\" render s.json -q --frames 0-1 --no-contact-sheet").code, 0);
  const std::map<std::string, std::string> before = checksums(dir_ / "o");
  const Result r = sh("ulimit -f 16; trap '' XFSZ; \"$F\" render s.json -q --frames 2-3");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("frame.0002.exr: cannot write EXR"), std::string::npos) << r.err;
  EXPECT_EQ(names(dir_ / "o"), (std::set<std::string>{"frame.0000.exr", "frame.0001.exr", "manifest.json", ".manifest.json.lock",
                                                       ".manifest.json.journal"}));
  EXPECT_EQ(checksums(dir_ / "o"), before);
  // The failed render had claimed frames 2-3 before it started: verify names them missing.
  const Result v = sh("\"$F\" verify --files o/manifest.json");
  EXPECT_EQ(v.code, 1);
  EXPECT_EQ(count_of(v.out, "  OK\n"), 2u) << v.out;
  EXPECT_EQ(count_of(v.out, "MISSING"), 2u) << v.out;
}

TEST_F(Sequence, VerifyNamesAnAlteredFrameWithItsDifference) {
  write_shot("s.json", 3, R"({"dir": "o", "resolution": [32, 18], "spp": 2, "integrator": "direct", "aovs": ["depth"]})");
  ASSERT_EQ(sh("\"$F\" render s.json -q").code, 0);
  const Result good = sh("\"$F\" verify o/manifest.json");
  ASSERT_EQ(good.code, 0) << good.out << good.err;
  EXPECT_EQ(count_of(good.out, "  OK\n"), 3u);

  // Alter one pixel of frame 1 (rewritten through OpenImageIO: other compression, other metadata).
  const std::string f1 = (dir_ / "o" / "frame.0001.exr").string();
  {
    auto in = OIIO::ImageInput::open(f1);
    ASSERT_TRUE(in);
    OIIO::ImageSpec spec = in->spec();
    std::vector<float> px(static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height) * static_cast<std::size_t>(spec.nchannels));
    ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data()));
    in->close();
    // Rewritten unchanged with another compression first: still OK.
    spec.attribute("compression", "piz");
    spec.attribute("Software", "another tool");
    const std::string copy = (dir_ / "o" / "frame.0001.copy.exr").string();
    auto out = OIIO::ImageOutput::create(copy);
    ASSERT_TRUE(out && out->open(copy, spec));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
    out->close();
    EXPECT_EQ(checksums(dir_ / "o").at("frame.0001.copy.exr"), checksums(dir_ / "o").at("frame.0001.exr"));
    fs::remove(copy);
    px[static_cast<std::size_t>(5 * spec.nchannels)] += 0.25f;  // R of pixel (5, 0)
    auto out2 = OIIO::ImageOutput::create(f1);
    ASSERT_TRUE(out2 && out2->open(f1, spec));
    ASSERT_TRUE(out2->write_image(OIIO::TypeDesc::FLOAT, px.data()));
    out2->close();
  }
  for (const std::string mode : {"--files", ""}) {
    const Result v = sh("\"$F\" verify " + mode + " o/manifest.json");
    EXPECT_EQ(v.code, 1) << mode;
    EXPECT_EQ(count_of(v.out, "  OK\n"), 2u) << v.out;
    EXPECT_TRUE(std::regex_search(v.out, std::regex("o/frame\\.0001\\.exr  MISMATCH  file != manifest; .*max abs diff 0\\.25 \\(R at 5,0\\), PSNR [0-9.]+ dB")))
        << mode << "\n" << v.out;
    EXPECT_NE(v.out.find("difference image"), std::string::npos) << v.out;
  }
  EXPECT_TRUE(fs::exists(dir_ / "o" / "verify-diff" / "frame.0001.diff.exr"));

  // A manifest whose recorded checksum differs from what the program renders: named too.
  std::string m = slurp(dir_ / "o" / "manifest.json");
  const std::map<std::string, std::string> sums = manifest_checksums(m);
  const std::string c2 = sums.at("frame.0002.exr");
  m.replace(m.find(c2), 64, std::string(64, '0'));
  std::ofstream(dir_ / "o" / "manifest.json") << m;
  const Result v = sh("\"$F\" verify o/manifest.json");
  EXPECT_EQ(v.code, 1);
  EXPECT_NE(v.out.find("o/frame.0002.exr  MISMATCH  render != manifest; file != manifest"), std::string::npos) << v.out;
  EXPECT_NE(v.out.find("o/frame.0000.exr  OK"), std::string::npos) << v.out;
  // A missing frame in --files mode.
  fs::remove(dir_ / "o" / "frame.0000.exr");
  EXPECT_NE(sh("\"$F\" verify --files o/manifest.json").out.find("o/frame.0000.exr  MISSING"), std::string::npos);
  // Not a manifest: bad input.
  std::ofstream(dir_ / "bad.json") << "{\"format\": \"something else\"}";
  const Result bad = sh("\"$F\" verify bad.json");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("/format"), std::string::npos) << bad.err;
}

TEST_F(Sequence, BadSequenceOptionsExitWithCode2) {
  write_shot("s.json", 2, R"({"dir": "o", "resolution": [32, 18], "spp": 1, "integrator": "preview"})");
  for (const char* bad : {"--shard 3/3", "--shard x/2", "--step 0", "--tile-size 6", "--tile-size abc", "--tile-size 99999999999"}) {
    const Result r = sh(std::string("\"$F\" render s.json -q ") + bad);
    EXPECT_EQ(r.code, 2) << bad;
    EXPECT_FALSE(fs::exists(dir_ / "o")) << bad;
  }
}

TEST_F(Sequence, VerifyNamesPlannedFramesThatNoShardRecorded) {
  write_shot("s.json", 4, R"({"dir": "o", "resolution": [16, 9], "spp": 1, "integrator": "preview"})");
  ASSERT_EQ(sh("\"$F\" render s.json -q --shard 0/2").code, 0);  // frames 0 and 2; shard 1 never runs
  const Result r = sh("\"$F\" verify o/manifest.json --files -q");
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_EQ(count_of(r.out, "  OK\n"), 2u) << r.out;
  EXPECT_EQ(count_of(r.out, "MISSING  planned but never recorded"), 2u) << r.out;
  // Once the other shard has run, everything verifies.
  ASSERT_EQ(sh("\"$F\" render s.json -q --shard 1/2").code, 0);
  EXPECT_EQ(sh("\"$F\" verify o/manifest.json --files -q").code, 0);
}

// The Slurm array job's logic with local processes: every shard script, then the verify script.
TEST_F(Sequence, SlurmScriptsRenderShardsAndVerifyTheMergedManifest) {
  write_shot("s.json", 7, R"({"dir": "o", "resolution": [32, 18], "spp": 1, "integrator": "direct"})");
  const std::string scripts = std::string(FLYTHROUGH_SOURCE_DIR) + "/scripts/slurm";
  const Result r = sh("FLYTHROUGH=\"$F\" bash '" + scripts + "/run_local.sh' 3 s.json cluster");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(count_of(r.out, "  OK\n"), 7u) << r.out;
  ASSERT_EQ(sh("\"$F\" render s.json -q --out single").code, 0);
  EXPECT_EQ(checksums(dir_ / "cluster"), checksums(dir_ / "single"));
  EXPECT_EQ(manifest_checksums(slurp(dir_ / "cluster" / "manifest.json")), checksums(dir_ / "single"));
  // A failing shard fails the whole run (and verification does not run).
  std::ofstream(dir_ / "fail_shard_1.sh") << "#!/bin/bash\ncase \" $* \" in *' --shard 1/'*) exit 3;; esac\nexec \"$F\" \"$@\"\n";
  fs::permissions(dir_ / "fail_shard_1.sh", fs::perms::owner_all);
  const Result bad = sh("FLYTHROUGH=\"$PWD/fail_shard_1.sh\" bash '" + scripts + "/run_local.sh' 3 s.json cluster2");
  EXPECT_EQ(bad.code, 3) << bad.out << bad.err;
  EXPECT_NE(bad.err.find("a shard failed"), std::string::npos) << bad.err;
  EXPECT_EQ(count_of(bad.out, "  OK\n"), 0u);
}
