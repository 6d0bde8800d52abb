#include "acslam/ros/slam_conversions.h"

#include <cstring>

namespace acslam {

const char* toString(SlamState s) {
  switch (s) {
    case SlamState::NotInitialized: return "NOT_INITIALIZED";
    case SlamState::Ok: return "OK";
    case SlamState::Lost: return "LOST";
  }
  return "?";
}

visualization_msgs::MarkerArray toPoseGraphMarkers(const std::vector<Keyframe>& keyframes,
                                                   const std::vector<PoseGraphEdge>& edges,
                                                   const std::string& frame_id, const ros::Time& stamp,
                                                   const std::string& ns) {
  visualization_msgs::MarkerArray arr;
  visualization_msgs::Marker nodes, odo, loops;
  int id = 0;
  for (auto* m : {&nodes, &odo, &loops}) {
    m->header.frame_id = frame_id;
    m->header.stamp = stamp;
    m->ns = ns;
    m->id = id++;
    m->action = visualization_msgs::Marker::ADD;
    m->pose.orientation.w = 1.0;
    m->color.a = 1.0;
  }
  nodes.type = visualization_msgs::Marker::SPHERE_LIST;
  nodes.scale.x = nodes.scale.y = nodes.scale.z = 0.06;
  nodes.color.b = 1.0;
  odo.type = loops.type = visualization_msgs::Marker::LINE_LIST;
  odo.scale.x = 0.01;
  loops.scale.x = 0.02;
  odo.color.g = 0.8;
  loops.color.r = 1.0;
  auto point = [](const Eigen::Vector3d& v) {
    geometry_msgs::Point p;
    p.x = v.x();
    p.y = v.y();
    p.z = v.z();
    return p;
  };
  for (const Keyframe& k : keyframes) nodes.points.push_back(point(k.world_T_camera.translation()));
  for (const PoseGraphEdge& e : edges) {
    if (e.from < 0 || e.to < 0 || e.from >= static_cast<int>(keyframes.size()) || e.to >= static_cast<int>(keyframes.size()))
      continue;
    auto& m = e.type == PoseGraphEdge::Type::LoopClosure ? loops : odo;
    m.points.push_back(point(keyframes[static_cast<std::size_t>(e.from)].world_T_camera.translation()));
    m.points.push_back(point(keyframes[static_cast<std::size_t>(e.to)].world_T_camera.translation()));
  }
  arr.markers = {nodes, odo, loops};
  return arr;
}

sensor_msgs::PointCloud2 toPointCloud(const std::vector<Eigen::Vector3d>& points, const std::string& frame_id,
                                      const ros::Time& stamp) {
  sensor_msgs::PointCloud2 c;
  c.header.frame_id = frame_id;
  c.header.stamp = stamp;
  c.height = 1;
  c.width = static_cast<uint32_t>(points.size());
  const char* names[3] = {"x", "y", "z"};
  for (uint32_t i = 0; i < 3; ++i) {
    sensor_msgs::PointField f;
    f.name = names[i];
    f.offset = 4 * i;
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    c.fields.push_back(f);
  }
  c.is_bigendian = false;
  c.point_step = 12;
  c.row_step = c.point_step * c.width;
  c.is_dense = true;
  c.data.resize(static_cast<std::size_t>(c.row_step));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const float xyz[3] = {static_cast<float>(points[i].x()), static_cast<float>(points[i].y()), static_cast<float>(points[i].z())};
    std::memcpy(&c.data[12 * i], xyz, 12);
  }
  return c;
}

std::vector<Eigen::Vector3d> mapPoints(const std::vector<Keyframe>& keyframes) {
  std::vector<Eigen::Vector3d> out;
  for (const Keyframe& k : keyframes)
    for (const auto& p : k.frame.points)
      if (p.z() > 0.0) out.push_back(k.world_T_camera * p);
  return out;
}

}  // namespace acslam
