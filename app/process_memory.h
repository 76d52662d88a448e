// app/process_memory.h: how the process keeps freed memory, set once at the start of a command.
#pragma once

namespace app {

// Keeps freed heap memory in the process for reuse instead of returning it to the kernel:
// allocations up to 256 MiB (a 4K film) come from the heap rather than fresh mappings (worker
// threads' arenas still map requests over 64 MiB), and the heap is not trimmed below 1 GiB.
// A sequence allocates the same large buffers every frame (the film, the converted EXR
// channels, the tiles' ray lists); fresh mappings cost a page fault per 4 KiB, which made
// converting a 1080p frame 4x slower. Peak memory grows by at most the buffers freed at once.
// Where glibc refuses a value its default stays (only slower); no effect under AddressSanitizer.
void keep_freed_memory();

}  // namespace app
