// GridMap <-> nav_msgs/OccupancyGrid and frontier messages (no ROS master needed).
#include <cmath>

#include "acslam/errors.h"
#include "acslam/ros/conversions.h"
#include "acslam/ros/slam_conversions.h"

#include <cstring>
#include "test_helpers.h"

using namespace acslam;

TEST(Conversions, OccupancyGridRoundTripKeepsValuesAndRotatedOrigin) {
  GridMap m(4, 3, 0.25, {1.5, -2.0, 0.3});
  m.set(0, 0, 0);
  m.set(3, 2, 100);
  m.set(1, 1, 42);
  const auto msg = toOccupancyGrid(m, "map", ros::Time(12.5));
  EXPECT_EQ(msg.header.frame_id, "map");
  EXPECT_EQ(msg.info.width, 4u);
  EXPECT_EQ(msg.info.height, 3u);
  EXPECT_EQ(msg.data[static_cast<std::size_t>(2 * 4 + 3)], 100);
  const GridMap back = fromOccupancyGrid(msg);
  EXPECT_EQ(back.data(), m.data());
  EXPECT_NEAR(back.origin().yaw, 0.3, 1e-6);
  EXPECT_NEAR(back.origin().x, 1.5, 1e-9);
  EXPECT_NEAR(back.resolution(), 0.25, 1e-6);
}

TEST(Conversions, InconsistentMessagesAreRejected) {
  nav_msgs::OccupancyGrid msg;
  msg.info.width = 3;
  msg.info.height = 3;
  msg.info.resolution = 0.05f;
  msg.data.assign(8, 0);
  EXPECT_THROW(fromOccupancyGrid(msg), MapError);
  msg.data.assign(9, 0);
  msg.info.resolution = 0.0f;
  EXPECT_THROW(fromOccupancyGrid(msg), MapError);
}

TEST(Conversions, FrontiersToPoseArrayAndMarkers) {
  GridMap m(10, 10, 0.1);
  Frontier f;
  f.point = {0.35, 0.45};
  f.cells = {{3, 4}, {3, 5}};
  f.size = 2;
  const auto poses = toPoseArray({f}, "map", ros::Time(1.0));
  ASSERT_EQ(poses.poses.size(), 1u);
  EXPECT_DOUBLE_EQ(poses.poses[0].position.x, 0.35);
  const auto markers = toMarkers(m, {f}, "map", ros::Time(1.0), "frontiers");
  ASSERT_EQ(markers.markers.size(), 2u);
  EXPECT_EQ(markers.markers[0].points.size(), 2u);
  EXPECT_EQ(markers.markers[1].points.size(), 1u);
}

TEST(Conversions, PoseGraphMarkersPointCloudAndState) {
  std::vector<Keyframe> kfs(3);
  for (int i = 0; i < 3; ++i) {
    kfs[static_cast<std::size_t>(i)].id = i;
    kfs[static_cast<std::size_t>(i)].world_T_camera.translation() = Eigen::Vector3d(i, 0, 0.3);
    kfs[static_cast<std::size_t>(i)].frame.points = {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, 0)};  // one without depth
  }
  std::vector<PoseGraphEdge> edges(3);
  edges[0].from = 0;
  edges[0].to = 1;
  edges[1].from = 1;
  edges[1].to = 2;
  edges[2].from = 0;
  edges[2].to = 2;
  edges[2].type = PoseGraphEdge::Type::LoopClosure;
  const auto m = toPoseGraphMarkers(kfs, edges, "robot_0/odom", ros::Time(2.0), "pose_graph");
  ASSERT_EQ(m.markers.size(), 3u);
  EXPECT_EQ(m.markers[0].points.size(), 3u);
  EXPECT_EQ(m.markers[1].points.size(), 4u);  // two tracking edges, two ends each
  EXPECT_EQ(m.markers[2].points.size(), 2u);  // one loop closure
  EXPECT_DOUBLE_EQ(m.markers[2].points[1].x, 2.0);
  const auto pts = mapPoints(kfs);
  ASSERT_EQ(pts.size(), 3u);  // the depth-less point is left out
  EXPECT_DOUBLE_EQ(pts[1].x(), 1.0);
  EXPECT_DOUBLE_EQ(pts[1].z(), 1.3);
  const auto cloud = toPointCloud(pts, "map", ros::Time(2.0));
  EXPECT_EQ(cloud.width, 3u);
  EXPECT_EQ(cloud.data.size(), 36u);
  float z = 0;
  std::memcpy(&z, &cloud.data[12 * 1 + 8], 4);
  EXPECT_FLOAT_EQ(z, 1.3f);
  EXPECT_STREQ(toString(SlamState::Lost), "LOST");
  EXPECT_STREQ(toString(SlamState::NotInitialized), "NOT_INITIALIZED");
}

TEST(Conversions, PosesTransformsPathsAndSphereLists) {
  const Pose2D q{1.0, -2.0, M_PI / 2};
  const auto tf = toTransform(q, 4.0, "map", "uav_0/map", ros::Time(3.0));
  EXPECT_EQ(tf.header.frame_id, "map");
  EXPECT_EQ(tf.child_frame_id, "uav_0/map");
  EXPECT_DOUBLE_EQ(tf.transform.translation.y, -2.0);
  EXPECT_DOUBLE_EQ(tf.transform.translation.z, 4.0);
  EXPECT_NEAR(tf.transform.rotation.z, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(tf.transform.rotation.w, std::sqrt(0.5), 1e-12);
  const auto path = toPathMsg({{0, 0, 0}, q}, "map", ros::Time(3.0), 0.5);
  EXPECT_EQ(path.header.frame_id, "map");
  ASSERT_EQ(path.poses.size(), 2u);
  EXPECT_EQ(path.poses[1].header.frame_id, "map");
  EXPECT_DOUBLE_EQ(path.poses[1].pose.position.x, 1.0);
  EXPECT_DOUBLE_EQ(path.poses[1].pose.position.z, 0.5);
  std_msgs::ColorRGBA c;
  c.g = 1.0f;
  c.a = 1.0f;
  const auto m = toSphereList({{1, 2}, {3, 4}}, 0.1, "map", ros::Time(3.0), "robot_0/filtered", 0, 0.25, c);
  EXPECT_EQ(m.type, visualization_msgs::Marker::SPHERE_LIST);
  EXPECT_EQ(m.action, visualization_msgs::Marker::ADD);
  ASSERT_EQ(m.points.size(), 2u);
  EXPECT_DOUBLE_EQ(m.points[1].y, 4.0);
  EXPECT_DOUBLE_EQ(m.points[1].z, 0.1);
  EXPECT_FLOAT_EQ(m.color.g, 1.0f);
  // rviz rejects an empty list: the marker is deleted instead
  EXPECT_EQ(toSphereList({}, 0.0, "map", ros::Time(3.0), "robot_0/filtered", 0, 0.25, c).action,
            visualization_msgs::Marker::DELETE);
}
