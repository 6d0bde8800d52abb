// Small filesystem helpers for the command-line tools.
#pragma once

#include <string>

namespace acslam {

// mkdir -p; throws acslam::Error naming `what` (e.g. "--out") and the directory when a level
// cannot be created or the result is not writable.
void makeDirectories(const std::string& dir, const std::string& what = "--out");

}  // namespace acslam
