// Shot files (with the deform block): parse_shot on the fuzzer's bytes.
#include "scenes/error.h"
#include "scenes/shot.h"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    scenes::parse_shot(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json", "/nonexistent");
  } catch (const scenes::InputError&) {
  }
  return 0;
}
