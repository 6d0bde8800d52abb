// WorldGeometry: the static solids of a world in a 2.5D raster, shared by physics, sensors
// and ground truth. A cell is either a map column (solid from the floor to wall_height) or
// free; boxes (rotated cuboids) are kept exactly and referenced from every cell their
// footprint overlaps, so ray casts walk the raster and test the exact box.
#pragma once

#include <memory>
#include <vector>

#include "acslam/grid_map.h"
#include "acslam/sim/world.h"

namespace acslam {
namespace sim {

struct Bounds {
  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;
};

// The raster of a world without a map: the bounding box of its boxes and robots plus a 0.5 m
// margin, in cells of the world's resolution (doubles: a far-away box gives a huge count).
struct RasterExtent {
  double origin_x = 0, origin_y = 0;
  double width = 0, height = 0;  // cells
};
RasterExtent rasterExtent(const WorldSpec& spec);
// WorldGeometry refuses larger rasters with a WorldError (about 1 GB of raster layers; e.g.
// 250 x 250 m at the default 0.05 m).
constexpr double kMaxRasterCells = 25e6;

class WorldGeometry {
 public:
  explicit WorldGeometry(const WorldSpec& spec);

  double resolution() const { return res_; }
  double originX() const { return ox_; }
  double originY() const { return oy_; }
  int width() const { return w_; }
  int height() const { return h_; }
  double wallHeight() const { return wall_height_; }
  double maxHeight() const { return max_height_; }  // highest solid
  Bounds bounds() const;
  const std::vector<Box>& boxes() const { return boxes_; }

  bool inRaster(int cx, int cy) const { return cx >= 0 && cy >= 0 && cx < w_ && cy < h_; }
  bool wallCell(int cx, int cy) const { return wall_[static_cast<std::size_t>(cy) * w_ + cx] != 0; }
  // Box indices referenced by a cell (footprint overlaps the cell).
  const uint32_t* cellBoxesBegin(int cx, int cy) const { return &box_ids_[box_begin_[idx(cx, cy)]]; }
  const uint32_t* cellBoxesEnd(int cx, int cy) const { return &box_ids_[box_begin_[idx(cx, cy) + 1]]; }
  double wallTexture() const { return wall_texture_; }
  // cos and sin of each box's yaw (hot in the renderer).
  double boxCos(uint32_t i) const { return box_cs_[2 * i]; }
  double boxSin(uint32_t i) const { return box_cs_[2 * i + 1]; }
  // Distance (in cells) from each cell's centre to the nearest cell holding a solid; ray casts
  // jump over free space with it.
  float freeDistance(int cx, int cy) const { return free_dist_[idx(cx, cy)]; }
  // Bounding box of the solids (walls and boxes), for patterns such as the UAV's lawnmower.
  Bounds contentBounds() const { return content_; }
  double floorTexture() const { return floor_texture_; }

  // Is any solid within `radius` of (x, y) between heights zlo and zhi? Reports what.
  bool solidNear(double x, double y, double radius, double zlo, double zhi, std::string* what = nullptr) const;

  // Obstacles intersecting the height band [zlo, zhi] rasterised at the world resolution
  // (a cell is an obstacle if it is a map column or its centre lies in a box footprint):
  // 100 obstacle, 0 free.
  GridMap obstacleGrid(double zlo, double zhi) const;
  // Ground truth for metrics: cells reachable (4-connected flood fill over free cells of the
  // ground robots' height band) from any seed are 0, obstacles 100, the rest -1.
  GridMap reachableFree(const std::vector<Point2D>& seeds) const;

 private:
  std::size_t idx(int cx, int cy) const { return static_cast<std::size_t>(cy) * w_ + cx; }
  double res_ = 0.05, ox_ = 0, oy_ = 0;
  int w_ = 0, h_ = 0;
  double wall_height_ = 2.5, max_height_ = 0, wall_texture_ = 0.7, floor_texture_ = 0.15;
  std::vector<uint8_t> wall_;
  std::vector<uint32_t> box_begin_, box_ids_;
  std::vector<Box> boxes_;
  std::vector<double> box_cs_;
  std::vector<float> free_dist_;
  Bounds content_;
};

// A world ready to simulate: the validated spec, its geometry, and the checks that need it
// (robots inside solids, UAVs inside geometry). Throws WorldError / MapError.
struct World {
  WorldSpec spec;
  std::unique_ptr<WorldGeometry> geometry;
  GridMap ground_truth;     // reachableFree from the ground robots' spawn poses
  double free_area_m2 = 0;  // of ground_truth
};

std::unique_ptr<World> openWorld(const std::string& path);
std::unique_ptr<World> openWorld(WorldSpec spec);

}  // namespace sim
}  // namespace acslam
