// fuzz/fuzz_file.h: the fuzzer's bytes as a file, for parsers that read from a path.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace fuzz {

// A per-process scratch directory under TMPDIR (created once, reused for every input).
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path d = [] {
    const std::filesystem::path p = std::filesystem::temp_directory_path() / ("flythrough_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    return p;
  }();
  return d;
}

// Writes data to scratch_dir() / name (replacing it) and returns the path.
inline std::filesystem::path write_input(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path p = scratch_dir() / name;
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p;
}

}  // namespace fuzz
