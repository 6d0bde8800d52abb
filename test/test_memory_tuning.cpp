// keepFreedMemory: large blocks come from the heap and stay there when freed (glibc).
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/wait.h>
#include <unistd.h>
#endif

#include "acslam/memory_tuning.h"

namespace {

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
// bytes in fresh mappings while a 20 MB block is held, and the heap's size after it is freed
struct Use {
  std::size_t mapped_while_held, mapped_before, heap_held, heap_after;
};
Use holdTwentyMegabytes() {
  const std::size_t n = std::size_t{20} << 20;
  Use u{};
  u.mapped_before = mallinfo2().hblkhd;
  char* p = static_cast<char*>(std::malloc(n));
  std::memset(p, 1, n);
  asm volatile("" : : "r"(p) : "memory");  // the block is used: no elision
  const struct mallinfo2 held = mallinfo2();
  u.mapped_while_held = held.hblkhd;
  u.heap_held = held.arena;
  std::free(p);
  u.heap_after = mallinfo2().arena;
  return u;
}
#endif

}  // namespace

TEST(MemoryTuning, KeepFreedMemoryTakesEffectWithGlibc) {
  // (a first version tested __GLIBC__ before any C library header defined it, and did nothing)
#if defined(__SANITIZE_ADDRESS__)
  EXPECT_FALSE(acslam::keepFreedMemory()) << "AddressSanitizer's mallopt takes none of glibc's settings";
#elif defined(__GLIBC__)
  const pid_t child = fork();  // in a child: the next test needs this process's defaults
  ASSERT_GE(child, 0);
  if (child == 0) _exit(acslam::keepFreedMemory() ? 0 : 1);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "keepFreedMemory() returned false";
#else
  EXPECT_FALSE(acslam::keepFreedMemory());
#endif
}

TEST(MemoryTuning, KeepFreedMemoryServesLargeBlocksFromTheHeapAndKeepsThem) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's allocator stands in for glibc's malloc, which is what this checks";
#elif defined(__GLIBC__)
  // control, in a child with glibc's defaults: the block is a fresh mapping
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const Use u = holdTwentyMegabytes();
    _exit(u.mapped_while_held >= u.mapped_before + (std::size_t{20} << 20) ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "with glibc's defaults a 20 MB block is mapped on its own";

  ASSERT_TRUE(acslam::keepFreedMemory());
  const Use u = holdTwentyMegabytes();
  EXPECT_EQ(u.mapped_while_held, u.mapped_before) << "the block comes from the heap";
  EXPECT_GE(u.heap_held, std::size_t{20} << 20);
  EXPECT_EQ(u.heap_after, u.heap_held) << "freed, it stays in the heap";
#else
  EXPECT_FALSE(acslam::keepFreedMemory());
#endif
}
