#include "acslam/ros/conversions.h"

#include <cmath>

#include "acslam/errors.h"

namespace acslam {

GridMap fromOccupancyGrid(const nav_msgs::OccupancyGrid& msg) {
  const auto& info = msg.info;
  if (!(info.resolution > 0.0f))
    throw MapError("OccupancyGrid: resolution " + std::to_string(info.resolution) + " must be > 0");
  const std::size_t n = static_cast<std::size_t>(info.width) * info.height;
  if (msg.data.size() != n)
    throw MapError("OccupancyGrid: data has " + std::to_string(msg.data.size()) + " cells, width x height = " +
                   std::to_string(n));
  const auto& q = info.origin.orientation;
  const double yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
  if (!std::isfinite(info.origin.position.x) || !std::isfinite(info.origin.position.y) || !std::isfinite(yaw))
    throw MapError("OccupancyGrid: the origin is not finite");
  GridMap map(static_cast<int>(info.width), static_cast<int>(info.height), info.resolution,
              {info.origin.position.x, info.origin.position.y, yaw});
  for (std::size_t i = 0; i < n; ++i) map.data()[i] = msg.data[i];
  return map;
}

nav_msgs::OccupancyGrid toOccupancyGrid(const GridMap& map, const std::string& frame_id, const ros::Time& stamp) {
  nav_msgs::OccupancyGrid msg;
  msg.header.frame_id = frame_id;
  msg.header.stamp = stamp;
  msg.info.map_load_time = stamp;
  msg.info.resolution = static_cast<float>(map.resolution());
  msg.info.width = static_cast<uint32_t>(map.width());
  msg.info.height = static_cast<uint32_t>(map.height());
  msg.info.origin.position.x = map.origin().x;
  msg.info.origin.position.y = map.origin().y;
  msg.info.origin.orientation.z = std::sin(map.origin().yaw / 2.0);
  msg.info.origin.orientation.w = std::cos(map.origin().yaw / 2.0);
  msg.data.assign(map.data().begin(), map.data().end());
  return msg;
}

geometry_msgs::PoseArray toPoseArray(const Frontiers& frontiers, const std::string& frame_id, const ros::Time& stamp) {
  geometry_msgs::PoseArray msg;
  msg.header.frame_id = frame_id;
  msg.header.stamp = stamp;
  for (const Frontier& f : frontiers) {
    geometry_msgs::Pose p;
    p.position.x = f.point.x;
    p.position.y = f.point.y;
    p.orientation.w = 1.0;
    msg.poses.push_back(p);
  }
  return msg;
}

visualization_msgs::MarkerArray toMarkers(const GridMap& map, const Frontiers& frontiers, const std::string& frame_id,
                                          const ros::Time& stamp, const std::string& ns) {
  visualization_msgs::MarkerArray arr;
  visualization_msgs::Marker cells, points;
  for (auto* m : {&cells, &points}) {
    m->header.frame_id = frame_id;
    m->header.stamp = stamp;
    m->ns = ns;
    m->action = visualization_msgs::Marker::ADD;
    m->pose.orientation.w = 1.0;
    m->color.a = 1.0;
  }
  cells.id = 0;
  cells.type = visualization_msgs::Marker::POINTS;
  cells.scale.x = cells.scale.y = map.resolution();
  cells.color.r = 1.0;
  cells.color.g = 0.5;
  points.id = 1;
  points.type = visualization_msgs::Marker::SPHERE_LIST;
  points.scale.x = points.scale.y = points.scale.z = 0.2;
  points.color.g = 0.8;
  points.color.b = 1.0;
  for (const Frontier& f : frontiers) {
    for (const Cell& c : f.cells) {
      geometry_msgs::Point p;
      const Point2D w = map.cellCenter(c);
      p.x = w.x;
      p.y = w.y;
      cells.points.push_back(p);
    }
    geometry_msgs::Point p;
    p.x = f.point.x;
    p.y = f.point.y;
    points.points.push_back(p);
  }
  arr.markers = {cells, points};
  return arr;
}

geometry_msgs::Pose toPose(const Pose2D& pose, double z) {
  geometry_msgs::Pose p;
  p.position.x = pose.x;
  p.position.y = pose.y;
  p.position.z = z;
  p.orientation.z = std::sin(pose.yaw / 2.0);
  p.orientation.w = std::cos(pose.yaw / 2.0);
  return p;
}

geometry_msgs::TransformStamped toTransform(const Pose2D& pose, double z, const std::string& parent,
                                            const std::string& child, const ros::Time& stamp) {
  geometry_msgs::TransformStamped tf;
  tf.header.frame_id = parent;
  tf.header.stamp = stamp;
  tf.child_frame_id = child;
  const geometry_msgs::Pose p = toPose(pose, z);
  tf.transform.translation.x = p.position.x;
  tf.transform.translation.y = p.position.y;
  tf.transform.translation.z = p.position.z;
  tf.transform.rotation = p.orientation;
  return tf;
}

nav_msgs::Path toPathMsg(const Path& path, const std::string& frame_id, const ros::Time& stamp, double z) {
  nav_msgs::Path msg;
  msg.header.frame_id = frame_id;
  msg.header.stamp = stamp;
  msg.poses.reserve(path.size());
  for (const Pose2D& q : path) {
    geometry_msgs::PoseStamped p;
    p.header = msg.header;
    p.pose = toPose(q, z);
    msg.poses.push_back(p);
  }
  return msg;
}

visualization_msgs::Marker toSphereList(const std::vector<Point2D>& points, double z, const std::string& frame_id,
                                        const ros::Time& stamp, const std::string& ns, int id, double scale,
                                        const std_msgs::ColorRGBA& color) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = id;
  m.type = visualization_msgs::Marker::SPHERE_LIST;
  m.action = points.empty() ? visualization_msgs::Marker::DELETE : visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = scale;
  m.color = color;
  for (const Point2D& q : points) {
    geometry_msgs::Point p;
    p.x = q.x;
    p.y = q.y;
    p.z = z;
    m.points.push_back(p);
  }
  return m;
}

}  // namespace acslam
