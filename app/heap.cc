#include "heap.h"

// Any C library header defines __GLIBC__; without one the check below would silently be false.
#include <cstdlib>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace humsynth::app {

void KeepFreedArraysInTheHeap() {
#if defined(__GLIBC__)
  // Thresholds far above any one capture's arrays (256 MiB served from the heap, trimmed past
  // 512 MiB free), so neither mmap nor trimming happens in practice.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
#endif
}

}  // namespace humsynth::app
