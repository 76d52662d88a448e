// app/device_config.h: the Embree device a render uses, portable or native, and the platform
// (mode, Embree kernel ISA, CPU) a manifest records for its frames.
//
//   app::DeviceOptions d{.portable = true, .embree_config = "max_isa=avx2"};
//   rtcNewDevice(app::embree_device_config(0, d).c_str());   // "isa=sse2,max_isa=avx2"
//   app::embree_isa(d);                                       // "sse2"
//
// Portable mode pins Embree's kernels to SSE2, whose hits are the same bits on every x86-64 CPU
// (its AVX, AVX2 and AVX-512 kernels differ from SSE2 and from each other in some hits' last
// bits). Everything else in the pixel path is CPU-independent in both modes: compiled without
// fused multiply-adds, elementary functions from portable/math.h. So portable checksums match
// on every x86-64 CPU; native ones only between machines whose Embree picks the same ISA.
#pragma once

#include <string>

namespace app {

struct DeviceOptions {
  bool portable = false;     // --portable or the shot's output.portable
  std::string embree_config; // --embree-config: appended to the device configuration
};

inline constexpr const char* kPortableIsa = "sse2";

// The options a command runs with: portable when the command line or the shot (or manifest)
// asks for it, the command line's Embree configuration.
inline DeviceOptions effective_device(const DeviceOptions& command_line, bool portable_by_input) {
  return {.portable = command_line.portable || portable_by_input, .embree_config = command_line.embree_config};
}

// "threads=N" (when threads > 0), "isa=sse2" (portable), then options.embree_config, joined by
// commas. Throws scenes::InputError naming --embree-config when it holds characters outside
// [A-Za-z0-9_=.,], a key Embree 3 does not document, an ISA name Embree does not know, or, in portable mode, an isa= that would undo the pin (max_isa= is allowed).
std::string embree_device_config(int threads, const DeviceOptions& options);

// The kernel ISA Embree uses under `options` on this CPU: the best this CPU supports (sse2,
// sse4.2, avx, avx2, avx512), replaced by an isa= and capped by a max_isa= in embree_config
// (Embree's rules), or kPortableIsa capped by max_isa= in portable mode.
std::string embree_isa(const DeviceOptions& options);

// This machine's CPU as /proc/cpuinfo names it ("model name"), or "unknown".
std::string cpu_model();

}  // namespace app
