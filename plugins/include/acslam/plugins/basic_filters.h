// The simplest frontier filters: MinSizeFilter drops frontiers with fewer cells than
// `min_size` (point-only frontiers count as size 1); PassThroughFilter keeps everything and is
// the neutral element of a chain (useful to disable a stage from YAML without editing lists).
#pragma once

#include "acslam/frontier_filter.h"

namespace acslam {

class MinSizeFilter : public FrontierFilter {
 public:
  Frontiers filter(const ExplorationContext& context, Frontiers frontiers) override;

 protected:
  void onInitialize() override;

 private:
  int min_size_ = 5;
};

class PassThroughFilter : public FrontierFilter {
 public:
  Frontiers filter(const ExplorationContext& context, Frontiers frontiers) override;
};

}  // namespace acslam
