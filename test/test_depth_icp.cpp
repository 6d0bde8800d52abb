// Depth-only alignment (acslam/slam/depth_icp.h): the subsampled cloud and its normals on
// synthetic planes, point-to-plane ICP recovering a known motion in a corner, the odometry
// prior filling what a single wall leaves free, and the tracker's LOST frames in front of a
// plain wall placed by the depth instead of a drifting odometry.
#include <cmath>

#include "acslam/sim/simulator.h"
#include "acslam/sim/slam_adapters.h"
#include <Eigen/Eigenvalues>

#include "acslam/slam/agent_slam.h"
#include "acslam/slam/depth_icp.h"
#include "acslam/slam/pose_graph.h"
#include "acslam/slam/rgbd_frame.h"
#include "acslam/slam/tracker.h"
#include "sim_helpers.h"

using namespace acslam;
using namespace acslam_test;

namespace {

struct Plane {
  Eigen::Vector3d n;  // unit normal (world)
  double d;           // n . x = d on the plane
};

// z-depth of the nearest plane along each pixel's ray, for a camera at world_T_camera (0 where
// no plane is hit within the camera's range)
cv::Mat renderPlanes(const PinholeCamera& cam, const Eigen::Isometry3d& world_T_camera, const std::vector<Plane>& planes) {
  cv::Mat depth(cam.height, cam.width, CV_32FC1, cv::Scalar(0));
  const Eigen::Vector3d o = world_T_camera.translation();
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d ray_c((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);  // z = 1
      const Eigen::Vector3d ray = world_T_camera.linear() * ray_c;
      double best = 0;
      for (const Plane& p : planes) {
        const double den = p.n.dot(ray);
        if (std::fabs(den) < 1e-9) continue;
        const double s = (p.d - p.n.dot(o)) / den;  // the depth z, since ray_c.z = 1
        if (s > 0 && (best == 0 || s < best)) best = s;
      }
      if (best >= cam.min_depth && best <= cam.max_depth) depth.at<float>(v, u) = static_cast<float>(best);
    }
  return depth;
}

// a camera looking along +x (optical z = world x, image right = world -y, down = world -z),
// turned by yaw about the world's z, at position (x, y, z)
Eigen::Isometry3d cameraAt(double x, double y, double z, double yaw) {
  Eigen::Matrix3d base;
  base << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * base;
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

double yawOf(const Eigen::Isometry3d& world_T_camera) {
  const Eigen::Vector3d axis = world_T_camera.linear().col(2);
  return std::atan2(axis.y(), axis.x());
}

Matrix6d weakPrior() { return Matrix6d::Identity() * 1e-6; }

}  // namespace

TEST(DepthCloud, PointsAndNormalsOfAPlaneAndItsEdges) {
  PinholeCamera cam;
  // a wall 1.5 m ahead (x = 1.5) seen by a camera 0.3 m above a floor (z = 0)
  const std::vector<Plane> wall = {{Eigen::Vector3d::UnitX(), 1.5}};
  const Eigen::Isometry3d T = cameraAt(0, 0, 0.3, 0);
  cv::Mat depth = renderPlanes(cam, T, wall);
  depth(cv::Rect(0, 0, 40, 120)).setTo(0.0f);                 // no depth on the left quarter
  depth(cv::Rect(120, 0, 40, 120)).setTo(1.0f);               // a step nearer on the right quarter
  const DepthCloud c = buildDepthCloud(depth, cam, 4);
  ASSERT_EQ(c.cols, 40);
  ASSERT_EQ(c.rows, 30);
  int valid = 0;
  for (int r = 0; r < c.rows; ++r)
    for (int k = 0; k < c.cols; ++k) {
      const std::size_t i = static_cast<std::size_t>(r * c.cols + k);
      const bool border = r == 0 || r + 1 == c.rows || k == 0 || k + 1 == c.cols;
      // columns 0 - 9 have no depth, 10 no left neighbour, 29 and 30 straddle the step
      const bool on_wall = !border && k >= 11 && k <= 28, on_step = !border && k >= 31;
      if (!on_wall && !on_step) {
        EXPECT_FALSE(c.valid(i)) << r << " " << k;
        continue;
      }
      ASSERT_TRUE(c.valid(i)) << r << " " << k;
      // z = the plane's distance in the camera, the normal back along the optical axis
      EXPECT_NEAR(c.points[i].z(), on_wall ? 1.5f : 1.0f, 1e-5);
      EXPECT_NEAR(c.points[i].x(), (k * 4 - cam.cx) * c.points[i].z() / cam.fx, 1e-5);
      EXPECT_NEAR(c.normals[i].z(), -1.0f, 1e-5);
      valid += on_wall;
    }
  EXPECT_GT(valid, 400);
  EXPECT_THROW(buildDepthCloud(depth, cam, 0), std::invalid_argument);
  EXPECT_THROW(buildDepthCloud(cv::Mat(120, 160, CV_8UC1, cv::Scalar(0)), cam, 4), std::invalid_argument);
}

TEST(DepthIcp, RecoversAKnownMotionInACorner) {
  PinholeCamera cam;
  // a corner: walls x = 2 and y = 1.2 and the floor, seen obliquely so each constrains the motion
  const std::vector<Plane> scene = {{Eigen::Vector3d::UnitX(), 2.0}, {Eigen::Vector3d::UnitY(), 1.2},
                                    {Eigen::Vector3d::UnitZ(), 0.0}};
  const Eigen::Isometry3d A = cameraAt(0, 0, 0.3, 0.35);
  const Eigen::Isometry3d B = cameraAt(0.06, -0.03, 0.3, 0.35 + 4.0 * M_PI / 180);
  const DepthCloud ca = buildDepthCloud(renderPlanes(cam, A, scene), cam, 4);
  const DepthCloud cb = buildDepthCloud(renderPlanes(cam, B, scene), cam, 4);
  const Eigen::Isometry3d truth = A.inverse() * B;  // a_T_b
  const DepthIcpResult r = alignDepthIcp(cb, ca, cam, Eigen::Isometry3d::Identity(), weakPrior());
  ASSERT_TRUE(r.ok);
  EXPECT_GT(r.correspondences, 500);
  const Eigen::Isometry3d e = truth.inverse() * r.dst_T_src;
  // exact planes: exact up to the convergence tolerance (the creases' points have no normal)
  EXPECT_LT(e.translation().norm(), 1e-4) << e.translation().transpose();
  EXPECT_LT(Eigen::AngleAxisd(e.linear()).angle() * 180 / M_PI, 1e-3);
  EXPECT_LT(r.rms, 1e-4);
  // the geometry's information is positive definite in a corner with a floor
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix6d>(r.information).eigenvalues().minCoeff(), 0.0);
  // the identity start moved: the answer is not the prior
  EXPECT_GT(truth.translation().norm(), 0.05);
}

TEST(DepthIcp, OnASingleWallThePriorHoldsWhatTheWallLeavesFree) {
  PinholeCamera cam;
  const std::vector<Plane> wall = {{Eigen::Vector3d::UnitX(), 1.0}};  // nothing but a wall 1 m ahead
  const Eigen::Isometry3d A = cameraAt(0, 0, 0.3, 0.0);
  // the truth: 5 cm along the wall (y), 3 cm toward it, 3 deg of yaw
  const Eigen::Isometry3d B = cameraAt(0.03, 0.05, 0.3, 3.0 * M_PI / 180);
  const DepthCloud ca = buildDepthCloud(renderPlanes(cam, A, wall), cam, 4);
  const DepthCloud cb = buildDepthCloud(renderPlanes(cam, B, wall), cam, 4);
  const Eigen::Isometry3d truth = A.inverse() * B;
  // the odometry: right along the wall, 1.5 deg and 2 cm off toward it
  const Eigen::Isometry3d odo = A.inverse() * cameraAt(0.01, 0.05, 0.3, 1.5 * M_PI / 180);
  Matrix6d info = Matrix6d::Zero();
  info.diagonal() << 1e4, 1e4, 1e4, 1e4, 1e4, 1e4;  // 1 cm, 0.57 deg
  DepthIcpParams p;
  p.information_scale = 1.0;
  const DepthIcpResult r = alignDepthIcp(cb, ca, cam, odo, info, p);
  ASSERT_TRUE(r.ok);
  const Eigen::Isometry3d wa = A * r.dst_T_src, wt = A * truth, wo = A * odo;
  // yaw and the distance to the wall come from the wall, to well within the odometry's errors
  EXPECT_NEAR(yawOf(wa), yawOf(wt), 0.1 * M_PI / 180);
  EXPECT_NEAR(wa.translation().x(), wt.translation().x(), 0.003);
  // along the wall the geometry says nothing: the estimate stays at the prior's y
  EXPECT_NEAR(wa.translation().y(), wo.translation().y(), 0.003);
  // the geometry's information: nothing along the wall
  // (in the tangent of dst_T_src: the src camera's axes)
  const Eigen::Vector3d along_cam = wa.linear().transpose() * Eigen::Vector3d::UnitY();
  EXPECT_LT(along_cam.dot(r.information.topLeftCorner<3, 3>() * along_cam), 1e-6 * r.information.trace());
  // too few correspondences (the wall out of range): no result
  PinholeCamera near = cam;
  near.max_depth = 0.5;
  const DepthCloud none = buildDepthCloud(renderPlanes(near, A, wall), near, 4);
  EXPECT_FALSE(alignDepthIcp(cb, none, cam, odo, info, p).ok);
}

// bare_wall_room with a poor odometry (per_rad 0.1): the robot drives up to the plain wall
// (LOST: nothing but the wall in view) and turns in front of it; the tracker with depth_icp
// keeps its yaw from the wall's normal, the one without follows the odometry's drift.
TEST(Tracker, DepthIcpHoldsTheYawWhileLostInFrontOfAPlainWall) {
  const auto w = sim::openWorld(
      writeWorld(readFile(sourceDir() + "/worlds/bare_wall_room.yaml") + "odometry_noise: {per_m: 0.02, per_rad: 0.1}\n"));
  sim::Simulator sim(*w, {0.01, 3});
  const sim::CameraSpec spec = w->spec.robots[0].camera;
  const PinholeCamera cam = sim::pinholeCamera(spec);
  const Eigen::Isometry3d base_T_cam = sim::CameraPose{0, 0, spec.mount_height, 0, 0}.toIsometry();
  const Pose2D spawn = w->spec.robots[0].pose;
  TrackerParams params;
  params.loop_closure = false;
  params.reanchor_after_frames = 0;
  params.level_motion = true;
  params.base_R_camera = base_T_cam.linear();
  params.fixed_height = true;
  params.camera_height = spec.mount_height;
  TrackerParams with_icp = params;
  with_icp.depth_icp = true;
  Tracker plain(cam, params), icp(cam, with_icp);
  OrbExtractor orb;
  AgentSlamParams::OdometryNoiseModel noise;
  noise.per_m = 0.02;
  noise.per_rad = 0.1;
  bool have_last = false;
  Pose2D last;
  long frames = 0, lost_frames = 0;
  double yaw_err_plain = 0, yaw_err_icp = 0, yaw_err_odom = 0;  // at the last frame
  double max_icp_pos = 0;
  sim.onCamera([&](std::size_t i, const sim::CameraFrame& f) {
    if (i != 0 || frames++ % 2) return;  // 5 Hz
    const Pose2D o = sim.odometry(0);
    const Eigen::Isometry3d odom_T_cam = sim::planarIsometry(o.x, o.y, o.yaw) * base_T_cam;
    RgbdFrame rf = orb.extract(f.intensity, f.depth, cam, f.stamp);
    rf.cloud = buildDepthCloud(f.depth, cam, with_icp.icp.cloud_step);
    const Matrix6d info = have_last ? odometryIncrementInformation(last, o, base_T_cam, noise) : Matrix6d::Identity();
    plain.track(rf, &odom_T_cam, have_last ? &info : nullptr);
    icp.track(rf, &odom_T_cam, have_last ? &info : nullptr);
    last = o;
    have_last = true;
    if (icp.state() == SlamState::Lost) ++lost_frames;
    const sim::BodyState s = sim.truth(0);
    const Eigen::Isometry3d truth = sim::planarIsometry(spawn.x, spawn.y, spawn.yaw).inverse() *
                                    sim::planarIsometry(s.x, s.y, s.yaw) * base_T_cam;
    yaw_err_plain = std::remainder(yawOf(plain.pose()) - yawOf(truth), 2 * M_PI);
    yaw_err_icp = std::remainder(yawOf(icp.pose()) - yawOf(truth), 2 * M_PI);
    yaw_err_odom = std::remainder(yawOf(odom_T_cam) - yawOf(truth), 2 * M_PI);
    max_icp_pos = std::max(max_icp_pos, (icp.pose().translation() - truth.translation()).norm());
  });
  auto drive = [&](double v, double om, double seconds) {
    for (int k = 0; k < static_cast<int>(seconds / 0.01); ++k) {
      sim.setCommand(0, v, om);
      sim.step();
    }
  };
  drive(0.0, 0.0, 0.5);  // initialise facing the bare wall 2.4 m away
  drive(0.4, 0.0, 4.5);  // up to 0.6 m from it: LOST
  const long lost_at_wall = lost_frames;
  const double before_turns = yaw_err_odom;
  for (int k = 0; k < 3; ++k) {  // turns of +-0.5 rad in front of the wall
    drive(0.0, 0.5, 1.0);
    drive(0.0, -0.5, 1.0);
  }
  ASSERT_GT(lost_at_wall, 0) << "the plain wall did not make the tracker LOST";
  ASSERT_EQ(icp.state(), SlamState::Lost);
  EXPECT_GT(icp.icpFrames(), 20);
  EXPECT_EQ(plain.icpFrames(), 0);
  const double deg = 180 / M_PI;
  RecordProperty("yaw_error_plain_mdeg", static_cast<int>(1000 * yaw_err_plain * deg));
  RecordProperty("yaw_error_icp_mdeg", static_cast<int>(1000 * yaw_err_icp * deg));
  // the turns moved the odometry's yaw error; the plain tracker follows it, the depth does not
  EXPECT_GT(std::fabs(yaw_err_odom - before_turns) * deg, 0.5) << "the odometry did not drift: no test";
  EXPECT_GT(std::fabs(yaw_err_plain) * deg, 0.5);
  EXPECT_LT(std::fabs(yaw_err_icp), 0.3 * std::fabs(yaw_err_plain)) << yaw_err_icp * deg << " vs " << yaw_err_plain * deg;
  EXPECT_LT(max_icp_pos, 0.10);
}
