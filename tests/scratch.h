// tests/scratch.h: scratch directories for tests that write files.
//
//   const std::filesystem::path d = test_support::fresh_dir("merge");   // empty, TMPDIR/flythrough_merge_PID
//   class MyTest : public test_support::ScratchDirTest { MyTest() : ScratchDirTest("mine") {} };
#pragma once

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstddef>
#include <filesystem>
#include <iterator>
#include <string>

namespace test_support {

// An empty directory TMPDIR/flythrough_NAME_PID (emptied if it exists); the caller removes it.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() / ("flythrough_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// The number of entries in directory d (hidden temporaries included).
inline std::size_t file_count(const std::filesystem::path& d) {
  return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(d), std::filesystem::directory_iterator()));
}

// A fixture whose dir_ is a fresh directory per test (PREFIX_TESTNAME), removed afterwards.
class ScratchDirTest : public ::testing::Test {
 protected:
  explicit ScratchDirTest(std::string prefix) : prefix_(std::move(prefix)) {}
  void SetUp() override { dir_ = fresh_dir(prefix_ + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name()); }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path dir_;

 private:
  std::string prefix_;
};

}  // namespace test_support
