// Linked with exactly fuzz/sources.cmake's sources and the parsers' external libraries (no
// acslam library): every function the fuzz targets reach must be defined there, or this link
// fails in the normal build (the fuzz build links the same list). Not run.
#include "fuzz_targets.h"

int main() {
  using Target = int (*)(const uint8_t*, size_t);
  const Target targets[] = {acslam_fuzz::fuzzWorld, acslam_fuzz::fuzzMap, acslam_fuzz::fuzzConfig, acslam_fuzz::fuzzSettings};
  return targets[0] == nullptr ? 1 : 0;
}
