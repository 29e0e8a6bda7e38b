// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>

namespace nbv {

// glibc's allocator, set for processes that allocate and free buffers of 0.1-10 MB for every
// snippet (renders and k-d trees in the oracle, tensors in the VIN). Its default, dynamic
// thresholds hand such buffers back to the kernel after use and fault them in again on the next
// snippet; in mesh_oracle that was 410k page faults and a fifth of its time for 88 snippets, and
// in the VIN it made the network 5x slower on some scenes (docs/pipeline.md, docs/vin.md).
// Fixes the mmap threshold at 32 MiB (the largest glibc accepts: smaller buffers come from the
// heap) and the trim threshold at 512 MiB. Call once at start.
void KeepFreedBuffers();

// Returns free heap memory to the kernel once more than `bytes` of it is held: with the thresholds
// fixed, freed buffers stay in the process, fragmented over the threads' arenas, and RSS would
// creep up over a long run; trimming now and then keeps it flat without faulting buffers in every
// time.
void ReturnFreeMemoryAbove(size_t bytes);

}  // namespace nbv
