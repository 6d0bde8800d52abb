// Helpers of the tools that print reports (benchmarks, summaries): peak memory and JSON strings.
#pragma once

#include <string>

namespace acslam {

// Peak resident set size of this process (MB), from getrusage.
double peakRssMb();
// `s` with '"' and '\' escaped, for a JSON string literal.
std::string jsonEscape(const std::string& s);

}  // namespace acslam
