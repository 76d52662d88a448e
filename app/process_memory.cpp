#include "app/process_memory.h"

#include <malloc.h>

namespace app {

void keep_freed_memory() {
  // Each call returns 0 where glibc refuses the value; the defaults then stay, which is only slower.
  mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
}

}  // namespace app
