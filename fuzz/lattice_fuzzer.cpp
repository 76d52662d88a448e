// Image-morph lattice files: parse_morph_lattices on the fuzzer's bytes (for 64 x 48 images).
#include "scenes/error.h"
#include "scenes/morph_lattice.h"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    scenes::parse_morph_lattices(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json", 64, 48);
  } catch (const scenes::InputError&) {
  }
  return 0;
}
