// Loading and saving map_server maps (YAML + PGM/PNG), with map_server's semantics:
// colour images are averaged to gray, `negate` inverts, occ = (255 - gray) / 255,
// occ > occupied_thresh -> 100, occ < free_thresh -> 0, otherwise -1 (trinary mode),
// a scaled value (scale mode) or the raw gray value (raw mode). Image row 0 is the top of
// the map, so it becomes the last grid row.
#pragma once

#include <string>

#include "acslam/grid_map.h"

namespace acslam {

struct MapMetadata {
  std::string yaml_path;
  std::string image_path;
  double resolution = 0.0;
  Pose2D origin;
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  std::string mode = "trinary";
};

// Throws acslam::MapError with a one-line message naming the file, key and value.
GridMap loadMap(const std::string& yaml_path, MapMetadata* meta = nullptr);

// Writes `<base>.yaml` and `<base>.pgm` (trinary: 0 free = 254, 100 = 0, unknown = 205).
void saveMap(const GridMap& map, const std::string& base_path);

}  // namespace acslam
