// glTF 2.0 files: load_gltf on the fuzzer's bytes as a .glb (when they start with "glTF") or a
// .gltf with embedded (data URI) buffers.
#include "fuzz/fuzz_file.h"
#include "scenes/error.h"
#include "scenes/gltf_loader.h"

#include <cstddef>
#include <cstdint>
#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const auto file = fuzz::write_input(glb ? "in.glb" : "in.gltf", data, size);
  try {
    scenes::load_gltf(file);
  } catch (const scenes::InputError&) {
  }
  return 0;
}
