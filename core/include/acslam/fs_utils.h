// Small filesystem helpers for the command-line tools.
#pragma once

#include <string>

namespace acslam {

// The directory part of `path`: what precedes its last '/', or "." when it has none.
std::string dirOf(const std::string& path);

// mkdir -p; throws acslam::Error naming `what` (e.g. "--out") and the directory when a level
// cannot be created or the result is not writable.
void makeDirectories(const std::string& dir, const std::string& what = "--out");

// Writes `content` to `path` atomically: a temporary file in the same directory, flushed, then
// renamed over `path`, so a reader never sees a half-written file. Throws acslam::Error naming
// the path and the reason.
void writeFileAtomic(const std::string& path, const std::string& content);

// Throws acslam::Error naming `what` and `dir` when the file system holding `dir` has fewer
// than `bytes` free (a full disk is reported before a run starts, not after it).
void requireFreeSpace(const std::string& dir, unsigned long long bytes, const std::string& what = "--out");

}  // namespace acslam
