// SPDX-License-Identifier: Apache-2.0
#include "util/allocator.h"

#include <malloc.h>

namespace nbv {

void KeepFreedBuffers() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

void ReturnFreeMemoryAbove(size_t bytes) {
  if (mallinfo2().fordblks > bytes) malloc_trim(0);
}

}  // namespace nbv
