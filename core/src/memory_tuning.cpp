#include "acslam/memory_tuning.h"

#include <cstdlib>  // defines __GLIBC__ where the C library is glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace acslam {

bool keepFreedMemory() {
#if defined(__GLIBC__)
  const int trim = mallopt(M_TRIM_THRESHOLD, 1 << 30);
  const int top = mallopt(M_TOP_PAD, 64 << 20);
  const int mmap = mallopt(M_MMAP_THRESHOLD, 32 << 20);
  return trim == 1 && top == 1 && mmap == 1;
#else
  return false;
#endif
}

}  // namespace acslam
