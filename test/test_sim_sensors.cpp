// sim_ode sensors: depth of a wall at a known distance, a box corner where the pinhole model
// puts it, the down-looking UAV camera, the laser, and ORB keypoints on textured and plain walls.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "acslam/sim/gaussian_blur.h"
#include "acslam/sim/simulator.h"
#include "acslam/sim/visualize.h"
#include "sim_helpers.h"

using namespace acslam;
using namespace acslam::sim;
using namespace acslam_test;

TEST(Camera, DepthOfAWallAtAKnownDistance) {
  const auto w = worldFrom("name: room\n" + roomWalls() + "robots: [{name: r, pose: [1.5, 2.5, 0.0]}]\n");
  Renderer r(*w->geometry);
  CameraSpec spec;
  CameraFrame f;
  r.render(spec, {1.5, 2.5, 0.3, 0.0, 0.0}, &f);
  ASSERT_EQ(f.depth.cols, 160);
  ASSERT_EQ(f.depth.rows, 120);
  // The east wall's inner face is at x = 5.9: depth (along the optical axis) 4.4 m in every
  // pixel that sees it, whatever the row and column.
  int wall_px = 0;
  for (int v = 0; v < 120; ++v)
    for (int u = 0; u < 160; ++u) {
      const float d = f.depth.at<float>(v, u);
      if (std::fabs(d - 4.4f) < 1e-4f) ++wall_px;
    }
  EXPECT_GT(wall_px, 160 * 40);
  EXPECT_NEAR(f.depth.at<float>(60, 80), 4.4, 1e-4);
  // bottom rows see the floor: depth = h / tan(angle below the axis)
  const double yv = (119 - spec.cy()) / spec.fy();
  EXPECT_NEAR(f.depth.at<float>(119, 80), 0.3 / yv, 1e-4);
  // a wall closer than min_range gives no depth
  r.render(spec, {5.7, 2.5, 0.3, 0.0, 0.0}, &f);
  EXPECT_EQ(f.depth.at<float>(60, 80), 0.0f);
}

TEST(Camera, BoxCornerLandsWherePinholeModelPredicts) {
  // A 1 m cube whose front face is the plane x = 2.5, left edge y = 1.0, top z = 1.0;
  // camera at the origin, 0.3 m high, looking along +x.
  const auto w = worldFrom(
      "name: box\nboxes: [{name: cube, center: [3.0, 0.5, 0.5], size: [1.0, 1.0, 1.0]}]\n"
      "robots: [{name: r, pose: [0.0, -1.0, 0.0]}]\n");
  Renderer r(*w->geometry);
  CameraSpec spec;
  CameraFrame f;
  r.render(spec, {0.0, 0.0, 0.3, 0.0, 0.0}, &f);
  // corner (2.5, 1.0, 1.0): x_c = -1.0, y_c = -0.7, z_c = 2.5
  const double u = spec.cx() + spec.fx() * (-1.0 / 2.5), v = spec.cy() + spec.fy() * (-0.7 / 2.5);
  const int ui = static_cast<int>(std::floor(u)) + 1;  // first pixel centre (integer) right of the edge
  const int vi = static_cast<int>(std::floor(v)) + 1;  // first pixel centre below the edge
  ASSERT_GT(ui, 1);
  ASSERT_GT(vi, 1);
  EXPECT_NEAR(f.depth.at<float>(vi, ui), 2.5, 1e-4) << "inside the corner";
  EXPECT_NE(f.depth.at<float>(vi, ui - 1), 2.5f) << "left of the left edge";
  EXPECT_NE(f.depth.at<float>(vi - 1, ui), 2.5f) << "above the top edge";
  // a pixel well inside the face
  EXPECT_NEAR(f.depth.at<float>(40, 40), 2.5, 1e-4);
}

TEST(Camera, DownLookingUavCameraSeesTopsAndFloor) {
  const auto w = worldFrom(
      "name: box\nboxes: [{name: crate, center: [0.0, 0.0, 0.5], size: [1.0, 1.0, 1.0]}]\n"
      "robots: [{name: r, pose: [3.0, 3.0, 0.0]}, {name: u, type: uav, pose: [0.0, 0.0, 0.0], altitude: 4.0}]\n");
  Renderer r(*w->geometry);
  CameraSpec spec = w->spec.robots[1].camera;
  EXPECT_DOUBLE_EQ(spec.pitch_deg, -90.0);
  CameraFrame f;
  r.render(spec, {0.0, 0.0, 4.0, 0.0, -M_PI / 2}, &f);
  EXPECT_NEAR(f.depth.at<float>(60, 80), 3.0, 1e-3);   // top of the crate
  EXPECT_NEAR(f.depth.at<float>(60, 159), 4.0, 1e-3);  // floor beside it: depth = altitude (pinhole depth)
  // the same camera at a slight tilt (generic path) agrees at the centre
  r.render(spec, {0.0, 0.0, 4.0, 0.0, -M_PI / 2 + 1e-3}, &f);
  EXPECT_NEAR(f.depth.at<float>(60, 80), 3.0, 1e-2);
}

TEST(Laser, RangesToWalls) {
  const auto w = worldFrom("name: room\n" + roomWalls() + "robots: [{name: r, pose: [1.5, 2.5, 0.0]}]\n");
  Renderer r(*w->geometry);
  LaserSpec spec;
  spec.beams = 360;
  LaserScanData s;
  r.scan(spec, 1.5, 2.5, 0.15, 0.0, &s);
  ASSERT_EQ(s.ranges.size(), 360u);
  // beam i points at angle_min + i * increment: find 0 and +90 degrees
  const auto at = [&](double a) { return s.ranges[static_cast<std::size_t>(std::lround((a - s.angle_min) / s.angle_increment))]; };
  EXPECT_NEAR(at(0.0), 4.4, 1e-4);
  EXPECT_NEAR(at(M_PI / 2), 2.4, 1e-4);
  EXPECT_NEAR(at(-M_PI / 2), 2.4, 1e-4);
  spec.max_range = 2.0;
  r.scan(spec, 1.5, 2.5, 0.15, 0.0, &s);
  EXPECT_TRUE(std::isinf(at(0.0)));
}

// Every third cell of the reachable free floor, both ways (poses for the agreement tests), and
// the shipped worlds with a real map loaded as a world (map columns).
std::vector<Point2D> freeCells(const GridMap& gt) {
  std::vector<Point2D> free;
  for (int y = 0; y < gt.height(); y += 3)
    for (int x = 0; x < gt.width(); x += 3)
      if (gt.at(x, y) == 0) free.push_back(gt.cellCenter(x, y));
  return free;
}

std::vector<std::pair<std::string, std::string>> agreementWorlds() {
  return {{"house", sourceDir() + "/worlds/house.yaml"},
          {"warehouse", sourceDir() + "/worlds/warehouse.yaml"},
          {"aws_house map", writeWorld("name: aws_house\nmap: " + houseMap() + "\nrobots: [{name: r, pose: [0.0, 0.0, 0.0]}]\n")}};
}

// Renderer::scan lists each solid for the beams its angular span covers; every beam tested
// against every solid gives the same ranges, for full and partial fields of view (spans that
// wrap past the first beam, or past the field's ends) and heights below and above furniture.
TEST(Laser, CulledScanEqualsEveryBeamAgainstEverySolid) {
  for (const auto& [name, path] : agreementWorlds()) {
    const auto w = openWorld(path);
    Renderer r(*w->geometry);
    const std::vector<Point2D> free = freeCells(w->ground_truth);
    ASSERT_GT(free.size(), 1000u);
    long beams = 0, returns = 0;
    for (const auto& [n, fov] : std::vector<std::pair<int, double>>{{180, 360.0}, {97, 270.0}, {31, 90.0}, {1, 10.0}})
      for (int k = 0; k < 25; ++k) {
        LaserSpec spec;
        spec.beams = n;
        spec.fov_deg = fov;
        const Point2D& q = free[(static_cast<std::size_t>(k) * 7919u + n) % free.size()];
        const double z = k % 3 == 0 ? 0.6 : 0.15, yaw = -3.1 + 0.25 * k;
        LaserScanData fast, ref;
        r.scan(spec, q.x, q.y, z, yaw, &fast);
        r.scanReference(spec, q.x, q.y, z, yaw, &ref);
        ASSERT_EQ(fast.ranges.size(), ref.ranges.size());
        for (std::size_t i = 0; i < ref.ranges.size(); ++i) {
          EXPECT_EQ(fast.ranges[i], ref.ranges[i]) << path << " beams " << n << " fov " << fov << " pose " << k << " beam " << i;
          ++beams;
          returns += std::isfinite(ref.ranges[i]);
        }
      }
    EXPECT_GT(returns, beams / 2) << path;  // most beams meet a solid within 6 m
  }
}

TEST(Camera, OrbFindsManyKeypointsOnTexturedAndFewOnPlainWalls) {
  // bare_wall_room: robot_0 at (2.5, 2.0) faces the plain east wall (inner face x = 4.9); the
  // west wall behind it (inner face x = 0.1) is textured. Count the keypoints that lie on the
  // facing wall (depth equal to its distance), so that the weakly textured floor does not count.
  const auto w = openWorld(sourceDir() + "/worlds/bare_wall_room.yaml");
  Renderer r(*w->geometry);
  const CameraSpec spec = w->spec.robots[0].camera;
  auto onWall = [&](double x, double yaw, double wall_dist) {
    CameraFrame f;
    r.render(spec, {x, 2.0, 0.3, yaw, 0.0}, &f);
    int n = 0;
    for (const auto& k : detectOrb(f.intensity)) {
      const float d = f.depth.at<float>(static_cast<int>(k.pt.y), static_cast<int>(k.pt.x));
      n += std::fabs(d - wall_dist) < 0.02;
    }
    return n;
  };
  const int plain = onWall(3.4, 0.0, 1.5);         // 1.5 m from the bare wall
  const int textured = onWall(1.6, M_PI, 1.5);     // 1.5 m from the textured west wall
  EXPECT_LE(plain, 10);  // a few where the wall meets the floor
  EXPECT_GE(textured, 100);
  RecordProperty("orb_plain_wall", plain);
  RecordProperty("orb_textured_wall", textured);
}

TEST(Camera, TextureIsDeterministicAndDensityControlsIt) {
  int spots_dense = 0, spots_sparse = 0;
  for (int i = 0; i < 1000; ++i) {
    const double u = i * 0.061, v = 0.3 + (i % 7) * 0.05;
    EXPECT_EQ(Renderer::texture(u, v, 0.5, 1, 128), Renderer::texture(u, v, 0.5, 1, 128));
    spots_dense += Renderer::texture(u, v, 0.9, 1, 128) != 128;
    spots_sparse += Renderer::texture(u, v, 0.1, 1, 128) != 128;
    EXPECT_EQ(Renderer::texture(u, v, 0.0, 1, 128), 128);
  }
  EXPECT_GT(spots_dense, 800);
  EXPECT_LT(spots_sparse, 150);
}

// The optical blur (camera.blur_sigma) is a Gaussian on the intensity image of the simulator's
// camera; depth stays exact; an out-of-range sigma names the key.
TEST(Camera, BlurSigmaBlursIntensityOnly) {
  const std::string room = "name: room\n" + roomWalls();
  const auto sharp = worldFrom(room + "robots: [{name: r, pose: [1.5, 2.5, 0.0]}]\n");
  const auto soft = worldFrom(room + "robots: [{name: r, pose: [1.5, 2.5, 0.0], camera: {blur_sigma: 0.9}}]\n");
  ASSERT_DOUBLE_EQ(soft->spec.robots[0].camera.blur_sigma, 0.9);
  Simulator a(*sharp, {0.01, 1}), b(*soft, {0.01, 1});
  CameraFrame fa, fb;
  a.renderCamera(0, &fa);
  b.renderCamera(0, &fb);
  cv::Mat expected;
  cv::GaussianBlur(fa.intensity, expected, cv::Size(0, 0), 0.9, 0.9, cv::BORDER_REPLICATE);
  EXPECT_EQ(cv::norm(fb.intensity, expected, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(fb.intensity, fa.intensity, cv::NORM_INF), 10.0) << "the textured walls should change";
  EXPECT_EQ(cv::norm(fb.depth, fa.depth, cv::NORM_INF), 0.0);
  const std::string e = worldError(room + "robots: [{name: r, pose: [1.5, 2.5, 0.0], camera: {blur_sigma: 6}}]\n");
  EXPECT_NE(e.find("robots[0].camera.blur_sigma' = '6' is out of range [0, 5]"), std::string::npos) << e;
}

// The fast paths of Renderer::render against the per-pixel ray marcher, from random free
// poses: level cameras (one 2D ray per column), cameras looking straight down (every solid
// drawn face by face into a depth buffer) and tilted downward cameras (azimuth bins), on the
// shipped worlds (boxes) and on a real map loaded as a world (map columns).
TEST(Camera, FastRenderersAgreeWithThePerPixelRayMarcher) {
  for (const auto& [name, path] : agreementWorlds()) {
    const auto w = openWorld(path);
    Renderer r(*w->geometry);
    const std::vector<Point2D> free = freeCells(w->ground_truth);
    ASSERT_GT(free.size(), 1000u);
    // above the tallest solid (the condition of the path that draws faces)
    const double altitude = w->geometry->maxHeight() + 1.5;
    // down: the floor well inside the range; down_short: the floor beyond it (background);
    // tilted: every ray descends; oblique: the upper rows look above the horizon and solids
    // behind the camera are cut at its plane
    for (const std::string kind : {"level", "down", "down_short", "tilted", "oblique"}) {
      CameraSpec spec;
      double pitch = 0.0;
      if (kind != "level") {
        pitch = (kind == "tilted" ? -75.0 : kind == "oblique" ? -30.0 : -90.0) * M_PI / 180.0;
        spec.max_range = kind == "down_short" ? altitude - 0.57 : 8.0;  // 8: the experiment's UAV range
      }
      long depth_exact = 0, depth_5cm = 0, shade_same = 0, total = 0, no_depth = 0;
      for (int k = 0; k < 20; ++k) {
        const Point2D& q = free[(static_cast<std::size_t>(k) * 7919u) % free.size()];
        const CameraPose pose{q.x, q.y, kind == "level" ? 0.3 : altitude, -3.0 + 0.3 * k, pitch};
        CameraFrame fast, ref;
        r.render(spec, pose, &fast);
        r.renderReference(spec, pose, &ref);
        for (int i = 0; i < spec.width * spec.height; ++i) {
          const float d = std::fabs(fast.depth.ptr<float>()[i] - ref.depth.ptr<float>()[i]);
          depth_exact += d <= 1e-4f;
          depth_5cm += d <= 0.05f;
          shade_same += fast.intensity.data[i] == ref.intensity.data[i];
          no_depth += ref.depth.ptr<float>()[i] == 0.0f;
          ++total;
        }
      }
      const double exact = double(depth_exact) / total, near = double(depth_5cm) / total, same = double(shade_same) / total;
      SCOPED_TRACE(name + " " + kind);
      std::printf("%s %s: depth within 0.1 mm %.5f, within 5 cm %.5f, same intensity %.5f (%ld of %ld differ; "
                  "%ld without depth)\n",
                  name.c_str(), kind.c_str(), exact, near, same, total - shade_same, total, no_depth);
      if (kind == "level") {
        // a column's plane holds every ray of the column: the same hits, edges aside
        // (measured: 0.9992 or more in depth and intensity)
        EXPECT_GT(exact, 0.998);
        EXPECT_GT(same, 0.998);
      } else {
        // each face is drawn where its projection covers the pixel centres, the nearest kept:
        // what each pixel's ray meets first, pixels on an edge aside (measured: at most 1 of
        // the 384000 pixels differs)
        EXPECT_LE(total - depth_exact, 20);
        EXPECT_LE(total - shade_same, 20);
      }
    }
  }
}

// The depth noise: sigma = depth_noise * z^2, Gaussian (from the quantile table), zero depth
// untouched, deterministic per generator state.
TEST(Camera, DepthNoiseIsGaussianWithSigmaKZSquared) {
  const std::vector<float>& table = normalQuantileTable();
  ASSERT_EQ(table.size(), kNormalTableSize);
  double s1 = 0, s2 = 0;
  for (float q : table) {
    s1 += q;
    s2 += double(q) * q;
  }
  EXPECT_NEAR(s1 / table.size(), 0.0, 1e-6);
  EXPECT_NEAR(s2 / table.size(), 1.0, 1e-5);
  EXPECT_NEAR(table.front(), -table.back(), 1e-5);
  EXPECT_NEAR(table.back(), 4.33, 0.02);  // the quantile at 1 - 0.5 / 65536

  CameraSpec spec;
  spec.depth_noise = 0.0012;
  const float z = 4.0f;
  const double sigma = 0.0012 * z * z;
  std::mt19937_64 rng(42);
  long n = 0, within1 = 0, within2 = 0;
  double sum = 0, sum2 = 0;
  CameraFrame first;
  for (int k = 0; k < 20; ++k) {
    CameraFrame f;
    f.depth = cv::Mat(spec.height, spec.width, CV_32FC1, cv::Scalar(z));
    f.depth.at<float>(0, 0) = 0.0f;  // no return: stays 0
    applyDepthNoise(spec, rng, &f);
    EXPECT_EQ(f.depth.at<float>(0, 0), 0.0f);
    if (k == 0) first = f;
    for (int i = 1; i < spec.width * spec.height; ++i) {
      const double e = f.depth.ptr<float>()[i] - z;
      sum += e;
      sum2 += e * e;
      within1 += std::fabs(e) <= sigma;
      within2 += std::fabs(e) <= 2 * sigma;
      ++n;
    }
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_LT(std::fabs(mean), 4 * sigma / std::sqrt(double(n)));
  EXPECT_NEAR(sd / sigma, 1.0, 0.01);
  EXPECT_NEAR(double(within1) / n, 0.6827, 0.005);
  EXPECT_NEAR(double(within2) / n, 0.9545, 0.003);
  // the same generator state gives the same frame; the next state another one
  std::mt19937_64 again(42);
  CameraFrame f;
  f.depth = cv::Mat(spec.height, spec.width, CV_32FC1, cv::Scalar(z));
  f.depth.at<float>(0, 0) = 0.0f;
  applyDepthNoise(spec, again, &f);
  EXPECT_EQ(cv::norm(f.depth, first.depth, cv::NORM_INF), 0.0);
  applyDepthNoise(spec, again, &f);
  EXPECT_GT(cv::norm(f.depth, first.depth, cv::NORM_INF), 0.0);
}

// gaussianBlurExact against cv::GaussianBlur(Size(0, 0), sigma, sigma, BORDER_REPLICATE), bit
// for bit: sizes from 2 x 2 to 320 x 240 (odd ones too), noise, checkerboards, gradients,
// constants, a lone bright column (every tap shows), sigmas around the kernel-size steps, the
// cameras' 0.9, random ones, and the inputs handed to OpenCV (a submatrix, one row, sigma 6).
TEST(Camera, ExactBlurIsOpenCvsGaussianBlur) {
  std::mt19937 rng(13);
  std::vector<double> sigmas = {0.05, 0.2, 0.3, 0.5, 0.75, 0.8, 0.9, 1.0, 1.2, 1.5, 2.0, 3.0, 4.0, 5.0, 5.05, 6.0};
  for (int k = 1; k <= 10; ++k) {  // the sigmas where cvRound(6 sigma + 1) | 1 steps, +- 1e-9
    sigmas.push_back((2 * k - 0.5) / 6.0 - 1e-9);
    sigmas.push_back((2 * k - 0.5) / 6.0 + 1e-9);
  }
  for (int k = 0; k < 20; ++k) sigmas.push_back(std::uniform_real_distribution<double>(0.01, 5.0)(rng));
  const std::vector<cv::Size> sizes = {{2, 2}, {8, 8}, {9, 7}, {15, 13}, {33, 2}, {2, 40}, {160, 120}, {161, 121}, {320, 240}};
  int compared = 0;
  for (const cv::Size& sz : sizes)
    for (int pattern = 0; pattern < 6; ++pattern) {
      cv::Mat img(sz, CV_8UC1);
      for (int y = 0; y < sz.height; ++y)
        for (int x = 0; x < sz.width; ++x) {
          uint8_t v = 0;
          switch (pattern) {
            case 0: v = static_cast<uint8_t>(rng()); break;
            case 1: v = ((x / 2 + y / 3) % 2) ? 255 : 0; break;
            case 2: v = static_cast<uint8_t>((x * 7 + y * 3) % 256); break;
            case 3: v = 255; break;
            case 4: v = x == sz.width / 2 ? 255 : 0; break;
            default: v = (rng() % 5 == 0) ? 255 : static_cast<uint8_t>(rng() % 3); break;
          }
          img.at<uint8_t>(y, x) = v;
        }
      const cv::Mat before = img.clone();
      for (double sigma : sigmas) {
        cv::Mat want, got;
        cv::GaussianBlur(img, want, cv::Size(0, 0), sigma, sigma, cv::BORDER_REPLICATE);
        gaussianBlurExact(img, got, sigma);
        ASSERT_EQ(got.size(), want.size());
        ASSERT_EQ(got.type(), CV_8UC1);
        ASSERT_EQ(cv::norm(got, want, cv::NORM_INF), 0.0) << sz << " pattern " << pattern << " sigma " << sigma;
        ++compared;
      }
      ASSERT_EQ(cv::norm(img, before, cv::NORM_INF), 0.0);  // the source is only read
    }
  // handed to OpenCV: a submatrix, a single row, a kernel of more than 31 taps; in place
  cv::Mat big(50, 60, CV_8UC1);
  cv::randu(big, 0, 256);
  for (const cv::Mat& in : {big(cv::Rect(3, 4, 40, 30)), big.row(7).clone(), big.clone()}) {
    cv::Mat want, got;
    cv::GaussianBlur(in, want, cv::Size(0, 0), 6.0, 6.0, cv::BORDER_REPLICATE);
    gaussianBlurExact(in, got, 6.0);
    ASSERT_EQ(cv::norm(got, want, cv::NORM_INF), 0.0);
    cv::GaussianBlur(in, want, cv::Size(0, 0), 0.9, 0.9, cv::BORDER_REPLICATE);
    gaussianBlurExact(in, got, 0.9);
    ASSERT_EQ(cv::norm(got, want, cv::NORM_INF), 0.0);
  }
  cv::Mat same = big.clone(), want;
  cv::GaussianBlur(big, want, cv::Size(0, 0), 0.9, 0.9, cv::BORDER_REPLICATE);
  gaussianBlurExact(same, same, 0.9);
  EXPECT_EQ(cv::norm(same, want, cv::NORM_INF), 0.0);
  EXPECT_EQ(compared, static_cast<int>(sizes.size() * 6 * sigmas.size()));
}
