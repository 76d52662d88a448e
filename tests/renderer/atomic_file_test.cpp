// Unit tests of renderer/atomic_file.h: atomic writes, failures and stale temporaries.
#include "renderer/atomic_file.h"

#include "renderer/error.h"
#include "tests/scratch.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

namespace renderer {
namespace {

namespace fs = std::filesystem;

using test_support::file_count;
using test_support::fresh_dir;

// #17: kill -9 leaves a render's temporary behind; the next render into the directory removes
// this host's temporaries of processes that no longer run, and nothing else.
TEST(AtomicFile, StaleTemporariesOfDeadProcessesOfThisHostAreRemoved) {
  const fs::path dir = fresh_dir("atomic_stale");
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ASSERT_EQ(::waitpid(child, nullptr, 0), child);  // its PID no longer runs
  std::string stale, other_host, live;
  write_atomically(dir / "frame.exr", [&](const fs::path& tmp) {
    std::ofstream(tmp) << "being written";
    live = tmp.filename().string();  // ".frame.exr.tmp-HOST-PID-N"
    const std::string pid = "-" + std::to_string(::getpid()) + "-";
    const auto at = live.find(pid);
    ASSERT_NE(at, std::string::npos) << live;
    stale = std::string(live).replace(at, pid.size(), "-" + std::to_string(child) + "-");
    const auto host = live.find(".tmp-") + 5;
    other_host = std::string(stale).replace(host, at - host, "some-other-node");
    for (const std::string& n : {stale, other_host, std::string(".notes.txt")}) std::ofstream(dir / n) << "x";
    EXPECT_EQ(remove_stale_temporaries(dir), 1u);  // only `stale`: not the live one, not another host's
    EXPECT_TRUE(fs::exists(tmp));
  });
  EXPECT_FALSE(fs::exists(dir / stale));
  EXPECT_TRUE(fs::exists(dir / other_host));
  EXPECT_TRUE(fs::exists(dir / ".notes.txt"));
  EXPECT_TRUE(fs::exists(dir / "frame.exr"));
  fs::remove_all(dir);
}

TEST(AtomicFile, FailingWriterLeavesNoFileAndKeepsTheOldOne) {
  const fs::path dir = fresh_dir("atomic");
  const fs::path target = dir / "frame.exr";
  std::ofstream(target) << "old";
  EXPECT_THROW(write_atomically(target,
                                [](const fs::path& tmp) {
                                  std::ofstream(tmp) << "partial";
                                  throw std::runtime_error("disk full");
                                }),
               Error);
  EXPECT_EQ(file_count(dir), 1u);
  std::ifstream in(target);
  std::string s;
  in >> s;
  EXPECT_EQ(s, "old");
  write_atomically(target, [](const fs::path& tmp) { std::ofstream(tmp) << "new"; });
  std::ifstream in2(target);
  in2 >> s;
  EXPECT_EQ(s, "new");
  EXPECT_EQ(file_count(dir), 1u);
  fs::remove_all(dir);
}

// Write failures surface as errors: a full device, through the helper every small file uses.
TEST(AtomicFile, AFullDiskIsAClearError) {
  try {
    write_whole_file("/dev/full", "some bytes");
    ADD_FAILURE() << "writing /dev/full did not throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::strerror(ENOSPC)), std::string::npos) << e.what();
  }
  const fs::path d = fresh_dir("atomic_text");
  write_file_atomically(d / "m.json", "{}\n");
  std::ifstream in(d / "m.json");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "{}\n");
  EXPECT_THROW(write_file_atomically(d / "no" / "dir" / "m.json", "{}"), Error);
  fs::remove_all(d);
}

}  // namespace
}  // namespace renderer
