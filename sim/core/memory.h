#pragma once
// glibc's malloc serves blocks above its mmap threshold (128 KiB at first) with fresh mmaps, and
// trims freed heap tops back to the kernel: every large buffer of a frame or of a run then costs
// page faults again. Raising both keeps large blocks on the heap and reuses their pages.

namespace gearsim {

/// mmap threshold 32 MiB (glibc's largest on 64-bit), trim threshold 1 GiB. Returns whether
/// glibc accepted both. Process-wide; call before the allocations it should affect.
bool KeepLargeAllocationsOnTheHeap();

}  // namespace gearsim
