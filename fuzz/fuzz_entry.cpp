// libFuzzer entry point of one target of fuzz_targets.h; fuzz/CMakeLists.txt builds it once per
// target with ACSLAM_FUZZ_FUNCTION naming the function. A return or acslam::Error is fine;
// anything else (another exception, a crash, a sanitizer report) aborts and is a finding.
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  ACSLAM_FUZZ_FUNCTION(data, size);
  return 0;
}
