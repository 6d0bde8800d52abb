// sim_ode world files: the schema as written, every error naming file, key and value, the
// geometric checks (robots inside solids), and the free area of the shipped worlds and of
// the real maps loaded as worlds.
#include <opencv2/imgcodecs.hpp>

#include "acslam/sim/geometry.h"
#include "acslam/sim/world_generator.h"
#include "sim_helpers.h"

using namespace acslam;
using namespace acslam::sim;
using namespace acslam_test;

namespace {
bool has(const std::string& s, const std::string& p) { return s.find(p) != std::string::npos; }
}  // namespace

TEST(WorldFile, TheIssueSchemaIsAcceptedAsWritten) {
  const std::string dir = makeTempDir();
  // a 10 x 10 m map with a wall across the middle, and the schema of the issue verbatim
  cv::Mat img(200, 200, CV_8UC1, cv::Scalar(254));
  img.row(100).setTo(0);
  cv::imwrite(dir + "/house.pgm", img);
  writeFile(dir + "/house_map.yaml", "image: house.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n");
  const std::string yaml =
      "name: house\n"
      "map: house_map.yaml   # optional: a map_server map\n"
      "wall_height: 2.5\n"
      "texture: 0.7\n"
      "boxes:\n"
      "  - {center: [2.0, 2.0, 0.35], size: [0.8, 0.6, 0.7], yaw: 0.0, texture: 0.9}\n"
      "robots:\n"
      "  - {name: robot_0, type: ground, pose: [5.0, 2.0, 0.0]}\n"
      "  - {name: robot_1, type: ground, pose: [5.0, 2.5, 0.0]}\n"
      "  - {name: uav_0, type: uav, pose: [5.0, 7.0, 0.0], altitude: 5.0}\n";
  writeFile(dir + "/w.yaml", yaml);
  const auto w = openWorld(dir + "/w.yaml");
  EXPECT_EQ(w->spec.name, "house");
  ASSERT_EQ(w->spec.robots.size(), 3u);
  EXPECT_EQ(w->spec.robots[2].type, AgentType::Uav);
  EXPECT_DOUBLE_EQ(w->spec.robots[2].altitude, 5.0);
  EXPECT_EQ(w->spec.boxes.size(), 1u);
  // Reachable: the lower half (y < 5 m) minus the box footprint; the wall row is solid.
  // image row 100 is grid row 99, so y < 4.95 m is reachable; the box covers 16 x 12 cells
  EXPECT_NEAR(w->free_area_m2, 10.0 * 4.95 - 0.8 * 0.6, 1e-6);
  EXPECT_TRUE(w->geometry->wallCell(10, 99));
  // with a map, a robot outside it is an error
  writeFile(dir + "/out.yaml", "name: w\nmap: house_map.yaml\nrobots: [{name: r, pose: [50, 1, 0]}]\n");
  try {
    openWorld(dir + "/out.yaml");
    FAIL() << "robot outside the map accepted";
  } catch (const WorldError& e) {
    EXPECT_TRUE(has(e.what(), "robots[0].pose' = '[50, 1, 0]'")) << e.what();
    EXPECT_TRUE(has(e.what(), "outside the world bounds")) << e.what();
  }
}

TEST(WorldFile, UnknownKeysListTheAcceptedOnes) {
  std::string e = worldError("name: w\ncolour: red\nrobots: [{name: r, pose: [1, 1, 0]}]\n");
  EXPECT_TRUE(has(e, "unknown key 'colour'")) << e;
  EXPECT_TRUE(has(e, "accepted keys: name, description, map, wall_height")) << e;
  EXPECT_TRUE(has(e, "line 2")) << e;
  e = worldError("name: w\nboxes: [{center: [1, 1, 1], size: [1, 1, 2], color: 3}]\nrobots: [{name: r, pose: [5, 5, 0]}]\n");
  EXPECT_TRUE(has(e, "unknown key 'boxes[0].color'")) << e;
  EXPECT_TRUE(has(e, "center, size, yaw, texture")) << e;
  e = worldError("name: w\nrobots: [{name: r, pose: [1, 1, 0], speed: 2}]\n");
  EXPECT_TRUE(has(e, "unknown key 'robots[0].speed'")) << e;
}

TEST(WorldFile, BadValuesNameKeyAndValue) {
  const std::string robot = "robots: [{name: r, pose: [5, 5, 0]}]\n";
  std::string e = worldError("name: w\nboxes: [{center: [1, 1, 1], size: [1, -0.5, 2]}]\n" + robot);
  EXPECT_TRUE(has(e, "boxes[0].size")) << e;
  EXPECT_TRUE(has(e, "-0.5")) << e;
  e = worldError("name: w\nboxes: [{center: [1, 1, 0.2], size: [1, 1, 2]}]\n" + robot);
  EXPECT_TRUE(has(e, "below the floor")) << e;
  e = worldError("name: w\ntexture: 1.5\n" + robot);
  EXPECT_TRUE(has(e, "key 'texture' = '1.5' is out of range [0, 1]")) << e;
  e = worldError("name: w\nwall_height: high\n" + robot);
  EXPECT_TRUE(has(e, "'wall_height' = 'high' is not a number")) << e;
  e = worldError("name: w\nrobots: [{name: u, type: uav, pose: [1, 1, 0], altitude: -2}]\n");
  EXPECT_TRUE(has(e, "robots[0].altitude' = '-2'")) << e;
  e = worldError("name: w\nrobots: [{name: r, type: tank, pose: [1, 1, 0]}]\n");
  EXPECT_TRUE(has(e, "robots[0].type' = 'tank' is not one of ground, uav")) << e;
  e = worldError("name: w\nrobots: [{name: r, pose: [1, 1]}]\n");
  EXPECT_TRUE(has(e, "robots[0].pose")) << e;
  e = worldError("name: w\nrobots: [{name: r, pose: [1, 1, 0]}, {name: r, pose: [2, 2, 0]}]\n");
  EXPECT_TRUE(has(e, "robots[1].name' = 'r' is used by another robot")) << e;
  e = worldError("name: w\nrobots: [{name: r, pose: [1, 1, 0], altitude: 3}]\n");
  EXPECT_TRUE(has(e, "only accepted for type uav")) << e;
  e = worldError("name: w\nrobots: [{name: r, pose: [1, 1, 0], camera: {width: 10000}}]\n");
  EXPECT_TRUE(has(e, "robots[0].camera.width' = '10000' is out of range [8, 640]")) << e;
  EXPECT_TRUE(has(worldError("name: w\n"), "missing key 'robots'"));
  EXPECT_TRUE(has(worldError("robots: [{name: r, pose: [1, 1, 0]}]\n"), "missing key 'name'"));
  e = worldError("name: w\nrobots: [{name: r, pose: [1, 1, 0]\n");
  EXPECT_TRUE(has(e, "YAML syntax error")) << e;
  EXPECT_TRUE(has(e, "line")) << e;
  EXPECT_TRUE(has(worldError(""), "empty"));
}

TEST(WorldFile, RobotsInsideSolidsAreRejected) {
  std::string e = worldError("name: w\n" + roomWalls() + "robots: [{name: robot_0, pose: [3.0, 0.1, 0.0]}]\n");
  EXPECT_TRUE(has(e, "robots[0].pose' = '[3, 0.1, 0]'")) << e;
  EXPECT_TRUE(has(e, "inside a solid (box 'south')")) << e;
  // under a table top (z 0.7-0.74) is fine, on a leg is not
  const std::string table =
      "  - {name: top, center: [2.0, 2.0, 0.72], size: [1.0, 1.0, 0.04]}\n"
      "  - {name: leg, center: [1.55, 1.55, 0.35], size: [0.05, 0.05, 0.7]}\n";
  EXPECT_NO_THROW(worldFrom("name: w\n" + roomWalls() + table + "robots: [{name: r, pose: [2.0, 2.0, 0.0]}]\n"));
  e = worldError("name: w\n" + roomWalls() + table + "robots: [{name: r, pose: [1.6, 1.6, 0.0]}]\n");
  EXPECT_TRUE(has(e, "box 'leg'")) << e;
  // UAV inside a tall box; and outside the world
  e = worldError("name: w\n" + roomWalls() + "  - {name: tower, center: [3, 2.5, 2.5], size: [1, 1, 5]}\n" +
                 "robots: [{name: r, pose: [1, 1, 0]}, {name: uav_0, type: uav, pose: [3, 2.5, 0], altitude: 4}]\n");
  EXPECT_TRUE(has(e, "robots[1].altitude' = '4'")) << e;
  EXPECT_TRUE(has(e, "inside geometry (box 'tower')")) << e;
}

TEST(WorldFile, MissingOrCorruptMap) {
  std::string e = worldError("name: w\nmap: nowhere.yaml\nrobots: [{name: r, pose: [1, 1, 0]}]\n");
  EXPECT_TRUE(has(e, "key 'map'")) << e;
  EXPECT_TRUE(has(e, "nowhere.yaml")) << e;
  const std::string dir = makeTempDir();
  writeFile(dir + "/bad.pgm", "garbage");
  writeFile(dir + "/m.yaml", "image: bad.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  writeFile(dir + "/w.yaml", "name: w\nmap: m.yaml\nrobots: [{name: r, pose: [1, 1, 0]}]\n");
  try {
    openWorld(dir + "/w.yaml");
    FAIL();
  } catch (const Error& ex) {
    EXPECT_TRUE(has(ex.what(), "bad.pgm")) << ex.what();
    EXPECT_TRUE(has(ex.what(), "w.yaml")) << ex.what();
  }
  // a robot on a solid map cell
  cv::Mat img(40, 40, CV_8UC1, cv::Scalar(0));
  cv::imwrite(dir + "/solid.pgm", img);
  writeFile(dir + "/s.yaml", "image: solid.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  writeFile(dir + "/w2.yaml", "name: w\nmap: s.yaml\nrobots: [{name: r, pose: [1, 1, 0]}]\n");
  try {
    openWorld(dir + "/w2.yaml");
    FAIL();
  } catch (const WorldError& ex) {
    EXPECT_TRUE(has(ex.what(), "solid map cell")) << ex.what();
  }
}

TEST(WorldFile, FreeAreaOfShippedWorlds) {
  struct Case {
    const char* file;
    double area, tol;
  };
  for (const Case& c : {Case{"empty_room.yaml", 27.84, 0.01}, Case{"house.yaml", 157.0, 0.03 * 157.0},
                        Case{"warehouse.yaml", 260.0, 0.03 * 260.0}}) {
    SCOPED_TRACE(c.file);
    const auto w = openWorld(sourceDir() + "/worlds/" + c.file);
    EXPECT_NEAR(w->free_area_m2, c.area, c.tol);
  }
  for (const char* small : {"two_rooms.yaml", "corridor_loop.yaml", "bare_wall_room.yaml"}) {
    SCOPED_TRACE(small);
    const auto w = openWorld(sourceDir() + "/worlds/" + small);
    EXPECT_GT(w->free_area_m2, 5.0);
  }
}

TEST(WorldFile, RealMapsLoadedAsWorlds) {
  // every cell that is not free becomes a solid column; reachable area from a spawn pose
  const std::string h = writeWorld("name: aws_house\nmap: " + houseMap() +
                                   "\nrobots: [{name: r, pose: [0.0, 0.0, 0.0]}]\n");
  const auto house = openWorld(h);
  EXPECT_NEAR(house->free_area_m2, 157.6, 0.03 * 157.6);
  const std::string wpath = writeWorld("name: aws_warehouse\nmap: " + warehouseMap() +
                                       "\nrobots: [{name: r, pose: [-3.0, 3.5, 0.0]}]\n");
  const auto wh = openWorld(wpath);
  EXPECT_NEAR(wh->free_area_m2, 234.0, 0.03 * 234.0);
  EXPECT_GT(house->geometry->maxHeight(), 2.4);
}

TEST(WorldGenerator, GeneratedWorldsOpenAreDeterministicAndConnected) {
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    const std::string text = generateWorld(seed);
    EXPECT_EQ(text, generateWorld(seed)) << "seed " << seed;
    EXPECT_NE(text, generateWorld(seed + 1000)) << "seed " << seed;
    const auto w = openWorld(writeWorld(text));  // robots in free space, the schema as the issue's
    ASSERT_EQ(w->spec.robots.size(), 3u);
    EXPECT_EQ(w->spec.name, "random_" + std::to_string(seed));
    const auto b = w->geometry->contentBounds();
    const double building = (b.max_x - b.min_x) * (b.max_y - b.min_y);
    EXPECT_GT(w->free_area_m2, 0.6 * building) << "seed " << seed << ": rooms cut off?\n" << text;
  }
  // without furniture and extra doors the reachable floor is every room's floor plus the doors:
  // the spanning tree of doors joins them all
  WorldGeneratorParams p;
  p.max_furniture = 0;
  p.extra_door = 0.0;
  p.min_cols = p.max_cols = 3;
  p.min_rows = p.max_rows = 2;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    const auto w = openWorld(writeWorld(generateWorld(seed, p)));
    const auto b = w->geometry->contentBounds();
    // interior minus the walls (0.1 m: 4 outer halves, 2 inner lines across x, 1 across y), doors add back 5 x 0.1 x 1
    const double W = b.max_x - b.min_x - 0.1, H = b.max_y - b.min_y - 0.1;
    const double floor = (W - 0.1) * (H - 0.1) - 2 * 0.1 * (H - 0.1) - 0.1 * (W - 0.1) + 2 * 0.1 * 0.1 + 5 * 0.1 * 1.0;
    EXPECT_NEAR(w->free_area_m2, floor, 0.04 * floor) << "seed " << seed;
  }
  p = WorldGeneratorParams();
  p.door_width = 3.0;
  EXPECT_THROW(generateWorld(1, p), std::invalid_argument);
}
