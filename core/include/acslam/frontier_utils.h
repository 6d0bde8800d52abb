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

// Splits a frontier's cells into pieces of bounded extent: from the first cell not yet taken, a
// breadth-first walk over the 8-connected cells of the group takes every cell within
// `max_steps` steps; repeated until every cell is taken. Cells not connected to the rest form
// their own pieces. max_steps <= 0 returns the cells as one piece.
std::vector<std::vector<Cell>> splitFrontierCells(const std::vector<Cell>& cells, int max_steps);

// Reads the common detector thresholds (`free_threshold`, `occupied_threshold`) from a
// plugin's parameters; throws acslam::PluginError if free_threshold > occupied_threshold.
OccupancyThresholds thresholdsFrom(const class ParamSet& params, const std::string& id);

}  // namespace acslam
