// Process-wide allocator settings for long mapping runs.
#pragma once

namespace acslam {

// glibc's malloc returns freed memory at the top of its heap to the kernel once more than 128 kB
// are free, and serves blocks above a threshold that adapts between 128 kB and 32 MB with fresh
// mappings; a map rebuild frees and reallocates arrays of that size every time, and the kernel
// zero-fills every page again on first touch (about 4 % of an exploration run, for 45 - 95 MB more peak
// memory to avoid it; see README "Speed"). keepFreedMemory() keeps up to 1 GB of freed memory in
// the heap, takes blocks up to 32 MB (glibc's maximum) from it and grows it by 64 MB at a time.
// The results do not change, only where the bytes live. Returns false where the allocator is not
// glibc's or refuses a setting; call it first thing in main.
bool keepFreedMemory();

}  // namespace acslam
