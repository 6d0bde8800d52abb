#include "acslam/plugins/basic_filters.h"

#include <algorithm>

namespace acslam {

void MinSizeFilter::onInitialize() { min_size_ = static_cast<int>(parameters().getInt("min_size")); }

Frontiers MinSizeFilter::filter(const ExplorationContext&, Frontiers frontiers) {
  requireInitialized("MinSizeFilter::filter");
  frontiers.erase(std::remove_if(frontiers.begin(), frontiers.end(),
                                 [&](const Frontier& f) { return std::max(f.size, 1) < min_size_; }),
                  frontiers.end());
  return frontiers;
}

Frontiers PassThroughFilter::filter(const ExplorationContext&, Frontiers frontiers) {
  requireInitialized("PassThroughFilter::filter");
  return frontiers;
}

}  // namespace acslam
