// Unit tests of renderer/sha256.h.
#include "renderer/sha256.h"

#include "renderer/error.h"
#include "tests/scratch.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace renderer {
namespace {

namespace fs = std::filesystem;

using test_support::fresh_dir;

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  const fs::path d = fresh_dir("sha_file");
  std::ofstream(d / "abc.txt") << "abc";
  EXPECT_EQ(sha256_file(d / "abc.txt"), sha256_hex("abc"));
  EXPECT_THROW(sha256_file(d / "missing"), Error);
  fs::remove_all(d);
}

}  // namespace
}  // namespace renderer
