// Manifests: read_manifest_file on the fuzzer's bytes as manifest.json (no journal beside it).
#include "app/manifest.h"
#include "fuzz/fuzz_file.h"
#include "scenes/error.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = fuzz::write_input("manifest.json", data, size);
  try {
    app::read_manifest_file(file);
  } catch (const scenes::InputError&) {
  }
  return 0;
}
