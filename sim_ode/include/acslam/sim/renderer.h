// Sensors of sim_ode, rendered by ray casting against WorldGeometry (the same solids the
// physics collides with). A level camera (pitch 0) is rendered one 2D ray per image column:
// each column of a level pinhole camera is a vertical plane, so one walk through the raster
// gives every solid in that plane and each pixel row is resolved analytically from them.
// A camera above every solid (the UAV's) draws the solids face by face into a depth buffer:
// they are all cuboids (the boxes, and the map columns merged into rectangles), each face's
// pixels are those whose centres its projection covers, each with its own ray's depth and
// texture position. Any other camera marches each pixel's ray through the raster (the slow
// reference the fast paths are tested against). Intensity is a deterministic procedural texture on every
// surface (random gray squares whose density is the surface's `texture`), so that ORB finds
// many keypoints on textured surfaces and few on plain ones.
#pragma once

#include <algorithm>
#include <climits>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "acslam/sim/geometry.h"

namespace acslam {
namespace sim {

struct CameraPose {
  double x = 0, y = 0, z = 0;  // optical centre in the world
  double yaw = 0;              // heading of the optical axis
  double pitch = 0;            // rad, positive up
  // world <- optical frame (z forward, x right, y down)
  Eigen::Isometry3d toIsometry() const;
};

struct CameraFrame {
  double stamp = 0;
  cv::Mat depth;      // CV_32FC1, metres along the optical axis; 0 = no return (out of range)
  cv::Mat intensity;  // CV_8UC1
};

struct LaserScanData {
  double stamp = 0;
  double angle_min = 0, angle_increment = 0;
  double range_min = 0, range_max = 0;
  std::vector<float> ranges;  // +inf: no return within range_max
};

class Renderer {
 public:
  explicit Renderer(const WorldGeometry& geometry);

  void render(const CameraSpec& spec, const CameraPose& pose, CameraFrame* out);
  // The same image by marching every pixel's ray on its own (slow; the fast paths of render
  // are tested against it).
  void renderReference(const CameraSpec& spec, const CameraPose& pose, CameraFrame* out) {
    renderGeneric(spec, pose, out);
  }
  // 2D scan at height z from (x, y), beams spread over fov centred on yaw.
  void scan(const LaserSpec& spec, double x, double y, double z, double yaw, LaserScanData* out) {
    scanImpl(spec, x, y, z, yaw, true, out);
  }
  // The same scan with every beam tested against every solid at the height (slow; scan's
  // culling is tested against it).
  void scanReference(const LaserSpec& spec, double x, double y, double z, double yaw, LaserScanData* out) {
    scanImpl(spec, x, y, z, yaw, false, out);
  }

  // The texture value of a surface point (exposed for tests).
  static uint8_t texture(double u, double v, double density, uint32_t surface, uint8_t base);

 private:
  // A surface's texture precomputed per texel over the surface's extent (the hash is the
  // hot spot otherwise); points outside the table are hashed as before, so a lookup always
  // returns exactly Renderer::texture's value.
  struct TexTable {
    int i0 = 0, j0 = 0, nx = 0, ny = 0;
    double density = 0;
    uint32_t surface = 0;
    uint8_t base = 0;
    std::vector<uint8_t> texels;
    uint8_t at(double u, double v) const;
  };
  static TexTable makeTable(double u0, double u1, double v0, double v1, double density, uint32_t surface, uint8_t base);
  const TexTable& boxTable(uint32_t box, int which) const { return box_tex_[4 * static_cast<std::size_t>(box) + which]; }
  struct Interval {
    double s_in, s_out;   // horizontal distances along the column plane
    double zlo, zhi;
    int kind;             // 0 map column, 1 box
    int face;             // entry face: 0 = x-normal, 1 = y-normal (map); box local axis (box)
    uint32_t box;
    uint32_t solid = 0;  // index into solids_ (level columns: the tie-break of equal s_in)
    // texture of the entry face at the entry point, the same for every row of the column
    double tex_u = 0;
    const TexTable* tex = nullptr;
  };
  // The solids the ray of `column` crosses within s_max (from gatherColumnSolids' lists),
  // nearest first, up to the first that hides the whole column.
  void collectIntervals(int column, double px, double py, double dx, double dy, double s_max, double cz,
                        double m_top, double m_bottom);
  void renderLevel(const CameraSpec& spec, const CameraPose& pose, CameraFrame* out);
  // A scan from the solids listed per beam by their angular span (cull), or from every solid.
  void scanImpl(const LaserSpec& spec, double x, double y, double z, double yaw, bool cull, LaserScanData* out);
  void renderGeneric(const CameraSpec& spec, const CameraPose& pose, CameraFrame* out);
  // Cameras above every solid (the UAV's): every solid is a cuboid (the boxes, and the map
  // columns merged into rectangles), drawn face by face into a depth buffer over the floor,
  // each pixel's depth and texture position from its own ray.
  bool renderAbove(const CameraSpec& spec, const CameraPose& pose, CameraFrame* out);
  struct Solid {
    double cx, cy;    // footprint centre
    double hx, hy;    // half sizes along the solid's own axes
    double c, s;      // cos, sin of its yaw
    double zlo, zhi;
    int32_t box;      // box index, or -1 for map columns (the map's world-aligned textures)
  };
  void buildSolids();
  // f(id, solid) for each solid whose footprint's bounding box meets [x0, x1] x [y0, y1], once
  template <class F>
  void forSolidsMeeting(double x0, double y0, double x1, double y1, F&& f);
  // boxSlab2D for a solid (the same arithmetic for a box)
  static bool solidSlab2D(const Solid& d, double px, double py, double dx, double dy, double* t0, double* t1,
                          int* face);
  std::vector<Solid> solids_;  // the map's rectangles, then the boxes in order
  std::size_t first_box_solid_ = 0;
  // solids per 1 m bucket of the raster's bounds (a solid in every bucket its footprint's
  // bounding box overlaps)
  double bucket_size_ = 1.0;
  int bucket_w_ = 0, bucket_h_ = 0;
  std::vector<uint32_t> bucket_begin_, bucket_ids_;
  std::vector<uint32_t> solid_stamp_;
  uint32_t solid_stamp_now_ = 0;
  std::vector<uint32_t> above_candidates_;
  std::vector<double> above_a_;  // (u - cx) / fx
  struct AboveRow {
    double b, rx, ry, dz;
  };
  std::vector<AboveRow> above_rows_;
  bool boxSlab2D(uint32_t box, double px, double py, double dx, double dy, double* t0, double* t1, int* face) const;
  uint8_t shadeSide(const Interval& iv, double x, double y, double z) const;
  uint8_t shadeHorizontal(int kind, uint32_t box, double x, double y, bool top) const;

  // floor, wall tops, the map columns' x- and y-facing sides, and per box its two side
  // axes, top and bottom (box_tex_[4 * box + 0..3])
  TexTable floor_tex_, wall_top_tex_, wall_side_tex_[2];
  uint8_t floorShade(double x, double y) const;
  std::vector<TexTable> box_tex_;
  const WorldGeometry& g_;
  // Each box is tested once per ray: a ray gets a new stamp, a box remembers the last one.
  void newRay() {
    if (++stamp_ == 0) {  // wrapped: reset the stamps
      std::fill(box_stamp_.begin(), box_stamp_.end(), 0);
      stamp_ = 1;
    }
  }
  bool firstVisit(uint32_t box) {
    if (box_stamp_[box] == stamp_) return false;
    box_stamp_[box] = stamp_;
    return true;
  }
  std::vector<uint32_t> box_stamp_;
  uint32_t stamp_ = 0;
  std::vector<Interval> intervals_;
  // renderLevel's per-row and per-column constants and the rows taken in the current column
  struct LevelScratch {
    std::vector<double> yv, cz_over_yv, ex, ey, hn, inv_hn;
    std::vector<uint32_t> claim;
  };
  LevelScratch level_;
  // Per frame of a level camera: the solids (solids_) whose footprint may meet each
  // column's ray within the range, from their corners' image span.
  struct ColumnSpan {
    uint32_t id;
    int c0, c1;
  };
  void gatherColumnSolids(const CameraPose& pose, const CameraSpec& spec, const LevelScratch& L);
  // col_spans_ into per-slot lists (columns or beams 0 .. slots - 1): col_begin_, col_ids_
  void listSpans(int slots);
  std::vector<ColumnSpan> col_spans_;
  std::vector<uint32_t> col_begin_, col_fill_, col_ids_;
};

}  // namespace sim
}  // namespace acslam
