#include "sim/core/memory.h"

#include <malloc.h>

namespace gearsim {

bool KeepLargeAllocationsOnTheHeap() {
  return mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024) == 1 &&
         mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024) == 1;
}

}  // namespace gearsim
