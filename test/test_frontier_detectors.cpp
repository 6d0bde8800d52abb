// Both frontier detectors and the basic filters on hand-made grids with known frontiers and
// on the real house map; plugins are used directly (no pluginlib) with their declared defaults.
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include <opencv2/imgproc.hpp>

#include "acslam/errors.h"
#include "acslam/frontier_utils.h"
#include "acslam/map_io.h"
#include "acslam/map_tools.h"
#include "acslam/plugins/basic_filters.h"
#include "acslam/plugins/opencv_frontier_detector.h"
#include "acslam/plugins/wavefront_frontier_detector.h"
#include "test_helpers.h"

using namespace acslam;
using namespace acslam_test;

namespace {

ParamSet defaults(const std::string& base, const std::string& type) {
  static const PluginCatalog cat = packageCatalog();
  const auto* d = cat.find(base, type);
  if (!d) throw std::runtime_error("not declared: " + type);
  return d->defaults();
}

template <class T>
std::unique_ptr<T> make(const std::string& type, const std::string& base,
                        const std::vector<std::pair<std::string, ParamValue>>& overrides = {}) {
  auto p = std::make_unique<T>();
  ParamSet ps = defaults(base, type);
  for (const auto& [k, v] : overrides) ps.set(k, v);
  p->initialize("test", ps);
  return p;
}

std::unique_ptr<OpenCvFrontierDetector> opencv() {
  return make<OpenCvFrontierDetector>("acslam::OpenCvFrontierDetector", "acslam::FrontierDetector");
}
std::unique_ptr<WavefrontFrontierDetector> wavefront() {
  return make<WavefrontFrontierDetector>("acslam::WavefrontFrontierDetector", "acslam::FrontierDetector");
}

// A 20 x 12 room with walls; the right wall has a 4-cell door (rows 4..7) opening to unknown.
GridMap roomWithDoor() {
  std::vector<std::string> rows;
  rows.push_back(std::string(20, '#') + std::string(10, '?'));
  for (int r = 1; r < 11; ++r) {
    std::string row = "#" + std::string(18, '.') + ((r >= 4 && r <= 7) ? "." : "#") + std::string(10, '?');
    rows.push_back(row);
  }
  rows.push_back(std::string(20, '#') + std::string(10, '?'));
  return gridFromAscii(rows);
}

void expectAllCellsAreFrontierCells(const GridMap& map, const Frontiers& fs) {
  OccupancyThresholds thr;
  for (const auto& f : fs) {
    EXPECT_EQ(f.size, static_cast<int>(f.cells.size()));
    for (const Cell& c : f.cells) EXPECT_TRUE(isFrontierCell(map, c.x, c.y, thr)) << c.x << "," << c.y;
    Cell pc;
    ASSERT_TRUE(map.worldToCell(f.point, &pc));
    EXPECT_TRUE(isFrontierCell(map, pc.x, pc.y, thr)) << "point must lie on a frontier cell";
  }
}

}  // namespace

TEST(FrontierCell, Definition) {
  const GridMap m = gridFromAscii({"..?", "...", "###"});
  OccupancyThresholds thr;
  EXPECT_TRUE(isFrontierCell(m, 1, 2, thr));   // next to the unknown
  EXPECT_TRUE(isFrontierCell(m, 1, 1, thr));   // diagonal neighbour
  EXPECT_FALSE(isFrontierCell(m, 0, 1, thr));  // no unknown neighbour
  EXPECT_FALSE(isFrontierCell(m, 2, 2, thr));  // unknown itself
  EXPECT_FALSE(isFrontierCell(m, 1, 0, thr));  // occupied
}

TEST(Wavefront, DoorOfARoomIsOneFrontier) {
  const GridMap m = roomWithDoor();
  const auto fs = wavefront()->detectOnMap(m, m.cellCenter(5, 5));
  ASSERT_EQ(fs.size(), 1u);
  // The door cells (x = 19, rows 4..7 from the top = y 4..7) are free with unknown neighbours.
  EXPECT_EQ(fs[0].size, 4);
  for (const Cell& c : fs[0].cells) EXPECT_EQ(c.x, 19);
  EXPECT_NEAR(fs[0].centroid.x, 1.95, 1e-9);
  EXPECT_NEAR(fs[0].centroid.y, 0.6, 1e-9);
  expectAllCellsAreFrontierCells(m, fs);
}

TEST(OpenCv, DoorOfARoomIsOneFrontier) {
  const GridMap m = roomWithDoor();
  // The door is next to the wall ends; with the default obstacle margin of 2 cells only its
  // middle would survive, so use margin 0 to see the whole door.
  auto d = make<OpenCvFrontierDetector>("acslam::OpenCvFrontierDetector", "acslam::FrontierDetector",
                                        {{"obstacle_margin", int64_t{0}}});
  const auto fs = d->detectOnMap(m);
  ASSERT_EQ(fs.size(), 1u);
  EXPECT_EQ(fs[0].size, 4);
  EXPECT_NEAR(fs[0].point.x, 1.95, 1e-9);
  expectAllCellsAreFrontierCells(m, fs);
}

// The min_radius test decides from the bounding box where it can: the same answer as
// cv::minEnclosingCircle on random point sets and contour-like walks of every size around the
// threshold, including circles of radius exactly r_min (two points 2 r_min apart).
TEST(OpenCv, EnclosingRadiusShortcutAgreesWithMinEnclosingCircle) {
  std::mt19937 rng(7);
  int decided_by_box = 0, total = 0;
  for (double r_min : {2.0, 5.0, 7.5}) {
    for (int trial = 0; trial < 3000; ++trial) {
      std::vector<cv::Point> pts;
      const int span = 1 + static_cast<int>(rng() % 24);
      const int n = 1 + static_cast<int>(rng() % 60);
      if (trial % 2 == 0) {
        for (int i = 0; i < n; ++i) pts.emplace_back(static_cast<int>(rng() % span), static_cast<int>(rng() % span));
      } else {  // a walk of neighbouring cells, as contours are
        cv::Point p(0, 0);
        for (int i = 0; i < 4 * n; ++i) {
          p.x += static_cast<int>(rng() % 3) - 1;
          p.y += static_cast<int>(rng() % 3) - 1;
          pts.push_back(p);
        }
      }
      cv::Point2f c;
      float r = 0;
      cv::minEnclosingCircle(pts, c, r);
      const cv::Rect box = cv::boundingRect(pts);
      const double wx = box.width - 1, wy = box.height - 1;
      decided_by_box += 0.5 * std::max(wx, wy) > r_min + 0.05 || 0.5 * std::hypot(wx, wy) < r_min - 0.05;
      ++total;
      ASSERT_EQ(OpenCvFrontierDetector::enclosingRadiusAbove(pts, r_min), r > r_min)
          << "r_min " << r_min << " trial " << trial << " r " << r << " box " << box;
    }
    const int d = static_cast<int>(2 * r_min);
    EXPECT_EQ(OpenCvFrontierDetector::enclosingRadiusAbove({{0, 0}, {d, 0}}, r_min), [&] {
      cv::Point2f c;
      float r = 0;
      cv::minEnclosingCircle(std::vector<cv::Point>{{0, 0}, {d, 0}}, c, r);
      return r > r_min;
    }()) << r_min;
  }
  // most sets are decided without computing the circle
  EXPECT_GT(decided_by_box, total / 2);
}

TEST(BothDetectors, OpenHalfPlaneAndTwoSeparateFrontiers) {
  // Left part free, right part unknown: one straight frontier along x = 9.
  std::vector<std::string> rows(20, std::string(10, '.') + std::string(10, '?'));
  const GridMap half = gridFromAscii(rows);
  const auto w = wavefront()->detectOnMap(half, half.cellCenter(2, 10));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].size, 20);
  const auto o = opencv()->detectOnMap(half);
  ASSERT_EQ(o.size(), 1u);
  EXPECT_GE(o[0].size, 18);  // Canny may drop the two border rows
  EXPECT_LE(o[0].size, 20);
  for (const Cell& c : o[0].cells) EXPECT_EQ(c.x, 9);

  // A wall splits the boundary: two frontiers for both detectors.
  for (int r = 8; r < 12; ++r) rows[static_cast<std::size_t>(r)] = std::string(10, '.') + "#" + std::string(9, '?');
  const GridMap split = gridFromAscii(rows);
  EXPECT_EQ(wavefront()->detectOnMap(split, split.cellCenter(2, 10)).size(), 2u);
  EXPECT_EQ(opencv()->detectOnMap(split).size(), 2u);
}

TEST(BothDetectors, NoFrontierInFullyKnownOrUnknownMaps) {
  const GridMap known = gridFromAscii({"#####", "#...#", "#...#", "#####"});
  EXPECT_TRUE(wavefront()->detectOnMap(known, known.cellCenter(2, 1)).empty());
  EXPECT_TRUE(opencv()->detectOnMap(known).empty());
  const GridMap unknown(30, 30, 0.05);
  EXPECT_TRUE(wavefront()->detectOnMap(unknown, {0.5, 0.5}).empty());
  EXPECT_TRUE(opencv()->detectOnMap(unknown).empty());
  const GridMap empty;
  EXPECT_TRUE(opencv()->detectOnMap(empty).empty());
}

TEST(Wavefront, OnlyReachableFrontiers) {
  // Two rooms separated by a full wall; the right room has a frontier the robot cannot reach.
  std::vector<std::string> rows = {
      "###########??",
      "#....#.....??",
      "#....#.....??",
      "#....#.....??",
      "###########??",
  };
  const GridMap m = gridFromAscii(rows);
  EXPECT_TRUE(wavefront()->detectOnMap(m, m.cellCenter(2, 2)).empty());
  EXPECT_EQ(wavefront()->detectOnMap(m, m.cellCenter(8, 2)).size(), 1u);
  auto d = make<OpenCvFrontierDetector>("acslam::OpenCvFrontierDetector", "acslam::FrontierDetector",
                                        {{"obstacle_margin", int64_t{0}}});
  EXPECT_EQ(d->detectOnMap(m).size(), 1u);  // OpenCV sees every frontier, reachable or not
}

TEST(Wavefront, StartsFromNearestFreeCellWhenRobotCellIsNotFree) {
  const GridMap m = roomWithDoor();
  // robot on the wall cell (0, 5): the nearest free cell is within the default 1 m
  EXPECT_EQ(wavefront()->detectOnMap(m, m.cellCenter(0, 5)).size(), 1u);
  auto strict = make<WavefrontFrontierDetector>("acslam::WavefrontFrontierDetector", "acslam::FrontierDetector",
                                                {{"start_search_radius", 0.0}});
  EXPECT_TRUE(strict->detectOnMap(m, m.cellCenter(0, 5)).empty());
}

TEST(Detectors, DetectReadsTheConfiguredMapOfTheContext) {
  const GridMap m = roomWithDoor();
  ExplorationContext ctx;
  RobotState r;
  r.pose = {m.cellCenter(5, 5).x, m.cellCenter(5, 5).y, 0};
  ctx.robots.push_back(r);  // no local map
  ctx.merged_map = &m;
  EXPECT_TRUE(wavefront()->detect(ctx).empty());
  auto merged = make<WavefrontFrontierDetector>("acslam::WavefrontFrontierDetector", "acslam::FrontierDetector",
                                                {{"map", std::string("merged")}});
  EXPECT_EQ(merged->detect(ctx).size(), 1u);
}

TEST(Detectors, InvalidParameterCombinationsThrowOnInitialize) {
  EXPECT_THROW((make<WavefrontFrontierDetector>("acslam::WavefrontFrontierDetector", "acslam::FrontierDetector",
                                                {{"connectivity", int64_t{6}}})),
               PluginError);
  EXPECT_THROW((make<OpenCvFrontierDetector>("acslam::OpenCvFrontierDetector", "acslam::FrontierDetector",
                                             {{"free_threshold", int64_t{90}}, {"occupied_threshold", int64_t{50}}})),
               PluginError);
  EXPECT_THROW((make<OpenCvFrontierDetector>("acslam::OpenCvFrontierDetector", "acslam::FrontierDetector",
                                             {{"canny_low", 200.0}, {"canny_high", 100.0}})),
               PluginError);
  WavefrontFrontierDetector uninitialized;
  ExplorationContext ctx;
  EXPECT_THROW(uninitialized.detect(ctx), PluginError);
}

TEST(RealMap, HousePartialMapFrontiers) {
  ASSERT_TRUE(fileExists(houseMap())) << "missing shared map " << houseMap();
  const GridMap truth = loadMap(houseMap());
  const Point2D start{0.0, 0.0};
  Cell sc;
  ASSERT_TRUE(truth.worldToCell(start, &sc));
  ASSERT_EQ(truth.at(sc), 0) << "start must be free in the house map";
  const GridMap partial = revealFrom(truth, start, 3.0);
  const auto w = wavefront()->detectOnMap(partial, start);
  const auto o = opencv()->detectOnMap(partial);
  EXPECT_GE(w.size(), 2u);
  EXPECT_GE(o.size(), 2u);
  expectAllCellsAreFrontierCells(partial, w);
  expectAllCellsAreFrontierCells(partial, o);
  for (const auto* fs : {&w, &o})
    for (const auto& f : *fs) EXPECT_LE(distance(f.point, start), 3.0 + 0.1);
  // Every OpenCV frontier cell that is reachable is also a wavefront frontier cell.
  std::set<std::pair<int, int>> wcells;
  for (const auto& f : w)
    for (const auto& c : f.cells) wcells.insert({c.x, c.y});
  std::size_t total = 0, shared = 0;
  for (const auto& f : o)
    for (const auto& c : f.cells) {
      ++total;
      shared += wcells.count({c.x, c.y});
    }
  EXPECT_GT(static_cast<double>(shared), 0.8 * static_cast<double>(total));
}

TEST(OpenCv, SameMapReusesTheResultChangedMapIsDetectedAgain) {
  ASSERT_TRUE(fileExists(houseMap())) << "missing shared map " << houseMap();
  const GridMap truth = loadMap(houseMap());
  const GridMap small = revealFrom(truth, {0.0, 0.0}, 3.0), large = revealFrom(truth, {0.0, 0.0}, 4.5);
  GridMap moved(small.width(), small.height(), small.resolution(),
                {small.origin().x + 1.0, small.origin().y, small.origin().yaw});
  moved.data() = small.data();
  GridMap one_cell = small;  // one more free cell next to a frontier cell
  const auto same = [](const Frontiers& a, const Frontiers& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (a[i].point.x != b[i].point.x || a[i].point.y != b[i].point.y || a[i].size != b[i].size ||
          a[i].cells.size() != b[i].cells.size() || a[i].source != b[i].source)
        return false;
      for (std::size_t k = 0; k < a[i].cells.size(); ++k)
        if (a[i].cells[k].x != b[i].cells[k].x || a[i].cells[k].y != b[i].cells[k].y) return false;
    }
    return true;
  };
  const auto d = opencv();
  const Frontiers first = d->detectOnMap(small);
  ASSERT_GE(first.size(), 2u);
  const Cell c = first[0].cells.front();
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      if (one_cell.inBounds(c.x + dx, c.y + dy) && one_cell.at(c.x + dx, c.y + dy) < 0) one_cell.set(c.x + dx, c.y + dy, 0);
  EXPECT_EQ(d->runs(), 1u);
  EXPECT_TRUE(same(d->detectOnMap(small), first));
  EXPECT_EQ(d->runs(), 1u);  // the equal grid reused the result
  // each changed map gives what a fresh detector finds, and not the previous answer
  std::size_t runs = 1;
  for (const GridMap* m : std::vector<const GridMap*>{&large, &moved, &one_cell, &small}) {
    const Frontiers again = d->detectOnMap(*m), fresh = opencv()->detectOnMap(*m);
    EXPECT_EQ(d->runs(), ++runs);  // detected anew
    EXPECT_TRUE(same(again, fresh));
    if (m != &small) {
      EXPECT_FALSE(same(again, first));
    }
  }
}

// detectOnMap runs on the box of the free and occupied cells grown by a few cells: the same
// frontiers (cells, order, points) as the whole grid, on partial maps of both shared maps with
// their unknown border, maps whose known cells touch the grid's edge, random grids with every
// kind of value (unknown -1 and below, the band between free and occupied), and parameters
// that reach further (obstacle margin 6, min_radius, split_length).
TEST(OpenCv, CropToTheKnownCellsGivesTheWholeGridsFrontiers) {
  const auto same = [](const Frontiers& a, const Frontiers& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (a[i].point.x != b[i].point.x || a[i].point.y != b[i].point.y || a[i].size != b[i].size ||
          a[i].centroid.x != b[i].centroid.x || a[i].centroid.y != b[i].centroid.y || a[i].cells.size() != b[i].cells.size())
        return false;
      for (std::size_t k = 0; k < a[i].cells.size(); ++k)
        if (a[i].cells[k].x != b[i].cells[k].x || a[i].cells[k].y != b[i].cells[k].y) return false;
    }
    return true;
  };
  std::vector<GridMap> maps;
  for (const std::string& file : {houseMap(), warehouseMap()}) {
    ASSERT_TRUE(fileExists(file)) << "missing shared map " << file;
    const GridMap truth = loadMap(file);
    Point2D start{0.0, 0.0};
    Cell sc;
    ASSERT_TRUE(truth.worldToCell(start, &sc));
    if (truth.at(sc) != 0)  // the first free cell from the centre
      for (int i = 0; i < truth.width() * truth.height(); ++i)
        if (truth.data()[static_cast<std::size_t>(i)] == 0) {
          start = truth.cellCenter(i % truth.width(), i / truth.width());
          break;
        }
    for (double r : {1.5, 3.0, 6.0, 100.0}) maps.push_back(revealFrom(truth, start, r));
  }
  std::mt19937 rng(11);
  for (int k = 0; k < 40; ++k) {
    const int w = 3 + static_cast<int>(rng() % 60), h = 3 + static_cast<int>(rng() % 60);
    GridMap m(w, h, 0.05, {0.0, 0.0, 0.0});
    std::fill(m.data().begin(), m.data().end(), int8_t{-1});
    // a blob of known cells somewhere (against an edge in a third of the grids)
    const int bw = 1 + static_cast<int>(rng() % w), bh = 1 + static_cast<int>(rng() % h);
    const int bx = k % 3 == 0 ? 0 : static_cast<int>(rng() % (w - bw + 1));
    const int by = k % 3 == 1 ? h - bh : static_cast<int>(rng() % (h - bh + 1));
    for (int y = by; y < by + bh; ++y)
      for (int x = bx; x < bx + bw; ++x) {
        const unsigned r = rng() % 20;
        m.set(x, y, r < 11 ? 0 : r < 14 ? 100 : r < 16 ? -1 : r < 17 ? -7 : r < 18 ? 40 : r < 19 ? 20 : 70);
      }
    maps.push_back(std::move(m));
  }
  GridMap empty(30, 20, 0.05, {0.0, 0.0, 0.0});
  std::fill(empty.data().begin(), empty.data().end(), int8_t{-1});
  maps.push_back(empty);
  const std::vector<std::vector<std::pair<std::string, ParamValue>>> settings = {
      {}, {{"obstacle_margin", int64_t{0}}}, {{"obstacle_margin", int64_t{6}}},
      {{"min_radius", 0.3}}, {{"split_length", 1.5}}, {{"canny_low", 10.0}, {"canny_high", 30.0}}};
  int with_frontiers = 0, cropped = 0;
  for (const auto& set : settings) {
    const auto d = make<OpenCvFrontierDetector>("acslam::OpenCvFrontierDetector", "acslam::FrontierDetector", set);
    for (std::size_t i = 0; i < maps.size(); ++i) {
      const Frontiers whole = d->detectWholeGrid(maps[i]);
      ASSERT_TRUE(same(d->detectOnMap(maps[i]), whole)) << "map " << i << " of " << maps.size();
      with_frontiers += !whole.empty();
    }
  }
  for (const GridMap& m : maps) {  // how many grids the crop cuts (those of the runs have a border)
    int lo = m.width(), hi = -1;
    for (int y = 0; y < m.height(); ++y)
      for (int x = 0; x < m.width(); ++x)
        if (m.at(x, y) >= 0 && m.at(x, y) != 40) lo = std::min(lo, x), hi = std::max(hi, x);
    cropped += hi >= 0 && (lo > 4 || hi < m.width() - 5);
  }
  EXPECT_GT(with_frontiers, static_cast<int>(settings.size() * maps.size()) / 2);
  EXPECT_GT(cropped, static_cast<int>(maps.size()) / 3);
}

// The detector's image rows, 16 cells at a time, against the per-cell rule: every byte value,
// rows of 1 - 70 cells (the tails), the thresholds' whole declared range (1 - 100) and beyond
// the byte range.
TEST(OpenCv, ImageRowIsThePerCellRule) {
  std::mt19937 rng(5);
  std::vector<int8_t> cells(256);
  for (int v = 0; v < 256; ++v) cells[static_cast<std::size_t>(v)] = static_cast<int8_t>(v - 128);
  std::vector<std::pair<int, int>> thresholds = {{25, 65}, {1, 1}, {100, 100}, {1, 100}, {0, 0},
                                                 {-200, -200}, {300, 300}, {-5, 127}, {128, 128}};
  for (int k = 0; k < 30; ++k) {
    const int a = 1 + static_cast<int>(rng() % 100), b = 1 + static_cast<int>(rng() % 100);
    thresholds.push_back({std::min(a, b), std::max(a, b)});
  }
  for (const auto& [fb, of] : thresholds) {
    OccupancyThresholds thr;
    thr.free_below = fb;
    thr.occupied_from = of;
    for (int n : {1, 15, 16, 17, 31, 70, 256}) {
      for (int start : {0, 3, 100, 186}) {
        if (start + n > 256) continue;
        std::shuffle(cells.begin(), cells.end(), rng);
        std::vector<unsigned char> img(static_cast<std::size_t>(n), 7), obs(static_cast<std::size_t>(n), 7);
        OpenCvFrontierDetector::imageRow(cells.data() + start, n, thr, img.data(), obs.data());
        for (int x = 0; x < n; ++x) {
          const int8_t v = cells[static_cast<std::size_t>(start + x)];
          const bool occ = thr.isOccupied(v);
          ASSERT_EQ(img[static_cast<std::size_t>(x)], occ ? 0 : (thr.isFree(v) ? 255 : 205))
              << "value " << int{v} << " thresholds " << fb << "/" << of;
          ASSERT_EQ(obs[static_cast<std::size_t>(x)], occ ? 255 : 0) << "value " << int{v};
        }
      }
    }
  }
}

namespace {

// splitFrontierCells as it was, with a std::map index: the reference for the dense index.
std::vector<std::vector<acslam::Cell>> splitReference(const std::vector<acslam::Cell>& cells, int max_steps) {
  if (max_steps <= 0 || cells.empty()) return {cells};
  std::map<std::pair<int, int>, std::size_t> index;
  for (std::size_t i = 0; i < cells.size(); ++i) index[{cells[i].x, cells[i].y}] = i;
  std::vector<int> depth(cells.size(), -1);
  std::vector<bool> taken(cells.size(), false);
  std::vector<std::vector<acslam::Cell>> pieces;
  for (std::size_t seed = 0; seed < cells.size(); ++seed) {
    if (taken[seed]) continue;
    std::vector<acslam::Cell> piece;
    std::vector<std::size_t> queue = {seed}, visited = {seed};
    depth[seed] = 0;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const std::size_t c = queue[q];
      taken[c] = true;
      piece.push_back(cells[c]);
      if (depth[c] >= max_steps) continue;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = index.find({cells[c].x + dx, cells[c].y + dy});
          if (it == index.end() || taken[it->second] || depth[it->second] >= 0) continue;
          depth[it->second] = depth[c] + 1;
          queue.push_back(it->second);
          visited.push_back(it->second);
        }
    }
    for (std::size_t v : visited) depth[v] = -1;
    pieces.push_back(std::move(piece));
  }
  return pieces;
}

}  // namespace

// The pieces of a split frontier, with the dense index, are the std::map version's: random
// blobs and lines (repeated cells included), negative coordinates, and two cells so far apart
// that the table falls back to the map.
TEST(FrontierUtils, SplitCellsMatchesTheMapIndexedVersion) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<acslam::Cell> cells;
    std::uniform_int_distribution<int> n_of(1, 400), span(1, trial % 3 == 0 ? 200 : 25), shift(-1000, 1000);
    const int n = n_of(rng), sx = span(rng), sy = span(rng), ox = shift(rng), oy = shift(rng);
    std::uniform_int_distribution<int> xs(0, sx), ys(0, sy);
    for (int i = 0; i < n; ++i) {
      if (trial % 4 == 1 && i > 0) {  // a random walk: long connected frontiers
        const acslam::Cell& p = cells.back();
        cells.push_back({p.x + std::uniform_int_distribution<int>(-1, 1)(rng), p.y + std::uniform_int_distribution<int>(-1, 1)(rng)});
      } else {
        cells.push_back({ox + xs(rng), oy + ys(rng)});
      }
    }
    if (trial % 10 == 0) cells.push_back({ox + 3000000, oy - 2000000});
    for (int steps : {0, 1, 3, 15}) {
      const auto got = acslam::splitFrontierCells(cells, steps), want = splitReference(cells, steps);
      ASSERT_EQ(got.size(), want.size()) << "trial " << trial << ", steps " << steps;
      for (std::size_t k = 0; k < got.size(); ++k) {
        ASSERT_EQ(got[k].size(), want[k].size()) << "trial " << trial << ", piece " << k;
        for (std::size_t j = 0; j < got[k].size(); ++j)
          ASSERT_TRUE(got[k][j].x == want[k][j].x && got[k][j].y == want[k][j].y) << "trial " << trial << ", piece " << k;
      }
    }
  }
}

TEST(Filters, MinSizeAndPassThrough) {
  Frontiers fs(3);
  fs[0].size = 3;
  fs[1].size = 10;
  fs[2].size = 5;
  ExplorationContext ctx;
  auto min5 = make<MinSizeFilter>("acslam::MinSizeFilter", "acslam::FrontierFilter");
  const auto kept = min5->filter(ctx, fs);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0].size, 10);
  EXPECT_EQ(kept[1].size, 5);
  auto min1 = make<MinSizeFilter>("acslam::MinSizeFilter", "acslam::FrontierFilter", {{"min_size", int64_t{1}}});
  Frontiers points(1);  // a point frontier (size 0) counts as one cell
  EXPECT_EQ(min1->filter(ctx, points).size(), 1u);
  auto pass = make<PassThroughFilter>("acslam::PassThroughFilter", "acslam::FrontierFilter");
  EXPECT_EQ(pass->filter(ctx, fs).size(), 3u);
}
