// Helpers shared by frontier detectors and filters.
#pragma once

#include <string>
#include <vector>

#include "acslam/frontier.h"
#include "acslam/grid_map.h"

namespace acslam {

// A free cell with at least one unknown cell among its 8 neighbours.
bool isFrontierCell(const GridMap& map, int x, int y, const OccupancyThresholds& thr);

// Builds a Frontier from its cells: centroid = mean of the cell centres, point = the cell
// centre nearest the centroid, size = number of cells. `cells` must not be empty.
Frontier makeFrontier(const GridMap& map, std::vector<Cell> cells, const std::string& source);

// Reads the common detector thresholds (`free_threshold`, `occupied_threshold`) from a
// plugin's parameters; throws acslam::PluginError if free_threshold > occupied_threshold.
OccupancyThresholds thresholdsFrom(const class ParamSet& params, const std::string& id);

}  // namespace acslam
