#include <gtest/gtest.h>
#include "heap.h"

#include <cstdlib>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace humsynth::app {
namespace {

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
// Whether a fresh 64 MiB array (a 16,000-frame clip's largest) is served by its own mmap: by
// default glibc maps anything past a threshold that starts at 128 KiB and adapts upwards to at
// most 32 MiB on 64-bit systems, so without the setting this one always is.
bool MappedOnItsOwn() {
  const std::size_t before = mallinfo2().hblks;
  // (Through a volatile pointer, so the compiler cannot drop the unused allocation.)
  char* volatile block = static_cast<char*>(std::malloc(64 << 20));
  block[0] = 1;
  const bool mapped = mallinfo2().hblks > before;
  std::free(block);
  return mapped;
}

TEST(Heap, LargeArraysComeFromTheHeapOnceKept) {
  KeepFreedArraysInTheHeap();
  EXPECT_FALSE(MappedOnItsOwn());
}
#endif

}  // namespace
}  // namespace humsynth::app
