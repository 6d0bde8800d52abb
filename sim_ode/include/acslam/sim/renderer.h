// Sensors of sim_ode, rendered by ray casting against WorldGeometry (the same solids the
// physics collides with). A level camera (pitch 0) is rendered one 2D ray per image column:
// each column of a level pinhole camera is a vertical plane, so one walk through the raster
// gives every solid in that plane and each pixel row is resolved analytically from them.
// Other cameras (the UAV's, looking down) march each pixel's ray through the raster from the
// height of the tallest solid. Intensity is a deterministic procedural texture on every
// surface (random gray squares whose density is the surface's `texture`), so that ORB finds
// many keypoints on textured surfaces and few on plain ones.
#pragma once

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
  Eigen::Isometry3d world_T_camera = Eigen::Isometry3d::Identity();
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
  // 2D scan at height z from (x, y), beams spread over fov centred on yaw.
  void scan(const LaserSpec& spec, double x, double y, double z, double yaw, LaserScanData* out);

  // The texture value of a surface point (exposed for tests).
  static uint8_t texture(double u, double v, double density, uint32_t surface, uint8_t base);

 private:
  struct Interval {
    double s_in, s_out;   // horizontal distances along the column plane
    double zlo, zhi;
    int kind;             // 0 map column, 1 box
    int face;             // entry face: 0 = x-normal, 1 = y-normal (map); box local axis (box)
    uint32_t box;
  };
  void collectIntervals(double px, double py, double dx, double dy, double s_max, double cz, double m_top,
                        double m_bottom);
  void renderLevel(const CameraSpec& spec, const CameraPose& pose, CameraFrame* out);
  void renderGeneric(const CameraSpec& spec, const CameraPose& pose, CameraFrame* out);
  bool boxSlab2D(uint32_t box, double px, double py, double dx, double dy, double* t0, double* t1, int* face) const;
  uint8_t shadeSide(const Interval& iv, double x, double y, double z) const;
  uint8_t shadeHorizontal(int kind, uint32_t box, double x, double y, bool top) const;

  const WorldGeometry& g_;
  std::vector<uint32_t> box_stamp_;
  uint32_t stamp_ = 0;
  std::vector<Interval> intervals_;
};

}  // namespace sim
}  // namespace acslam
