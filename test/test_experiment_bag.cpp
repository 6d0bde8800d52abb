// experiment.launch record:=true end to end: roslaunch (its own master on a free port) runs the
// two-rooms world for 10 s of simulated time with rosbag record, and ends with the experiment.
// The bag must be closed (no .bag.active), hold every published topic with its type and frames,
// and the run's results must equal those of the same run without visualisation (the
// acslam_experiment binary, same code, same seed): visualisation only reads.
#include <netinet/in.h>
#include <sys/socket.h>

#include <set>

#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <rosgraph_msgs/Clock.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>
#include <yaml-cpp/yaml.h>

#include "test_helpers.h"

using namespace acslam_test;

namespace {

// A TCP port that was free a moment ago (for the test's own ROS master).
int freePort() {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  if (s < 0) throw std::runtime_error("socket failed");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof(a);
  if (bind(s, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0 || getsockname(s, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    close(s);
    throw std::runtime_error("bind failed");
  }
  close(s);
  return ntohs(a.sin_port);
}

// The summary without what depends on the wall clock or the process.
YAML::Node results(const std::string& summary_json) {
  YAML::Node s = YAML::LoadFile(summary_json);
  for (const char* k : {"wall_s", "rtf", "wall_breakdown_s", "decision_cycle_ms", "decision_cycle_ms_median", "peak_rss_mb"})
    s.remove(k);
  return s;
}

std::string dump(const YAML::Node& n) {
  YAML::Emitter e;
  e << n;
  return e.c_str();
}

}  // namespace

TEST(ExperimentBag, RecordsEveryTopicClosesTheBagAndChangesNoResult) {
  const std::string dir = makeTempDir(), world = sourceDir() + "/worlds/two_rooms.yaml";
  const std::string bag = dir + "/viz/run.bag";
  const int port = freePort();
  const std::string launch = "PATH=/usr/bin:$PATH ROS_MASTER_URI=http://localhost:" + std::to_string(port) +
                             " timeout -s INT -k 15 120 roslaunch -p " + std::to_string(port) +
                             " acslam experiment.launch world:=" + world + " duration:=10 seed:=3 out:=" + dir +
                             "/viz record:=true";
  const CommandResult r = runCommand(launch);
  ASSERT_EQ(r.exit_code, 0) << launch << "\n" << r.out;
  ASSERT_TRUE(fileExists(dir + "/viz/summary.json")) << r.out;
  ASSERT_TRUE(fileExists(bag)) << r.out;
  EXPECT_FALSE(fileExists(bag + ".active")) << "rosbag record was not stopped cleanly";

  const CommandResult plain = runCommand(std::string(ACSLAM_EXPERIMENT_CLI) + " --world " + world +
                                         " --duration 10 --seed 3 --out " + dir + "/plain");
  ASSERT_EQ(plain.exit_code, 0) << plain.out;
  EXPECT_EQ(dump(results(dir + "/viz/summary.json")), dump(results(dir + "/plain/summary.json")));

  rosbag::Bag b(bag, rosbag::bagmode::Read);
  rosbag::View view(b);
  std::map<std::string, std::string> types;
  for (const rosbag::ConnectionInfo* c : view.getConnections()) types[c->topic] = c->datatype;
  const std::map<std::string, std::string> expected = {
      {"/clock", "rosgraph_msgs/Clock"},
      {"/tf", "tf2_msgs/TFMessage"},
      {"/tf_static", "tf2_msgs/TFMessage"},
      {"/experiment/merged_map", "nav_msgs/OccupancyGrid"},
      {"/experiment/ground_map", "nav_msgs/OccupancyGrid"},
      {"/experiment/iou_map", "nav_msgs/OccupancyGrid"},
      {"/experiment/robot_0/map", "nav_msgs/OccupancyGrid"},
      {"/experiment/uav_0/map", "nav_msgs/OccupancyGrid"},
      {"/experiment/robot_0/trajectory", "nav_msgs/Path"},
      {"/experiment/robot_1/plan", "nav_msgs/Path"},
      {"/experiment/frontiers", "visualization_msgs/MarkerArray"},
      {"/experiment/pose_graph", "visualization_msgs/MarkerArray"},
      {"/experiment/robots", "visualization_msgs/MarkerArray"},
      {"/experiment/goals", "geometry_msgs/PoseArray"},
      {"/experiment/summary", "std_msgs/String"}};
  for (const auto& [topic, type] : expected) {
    ASSERT_TRUE(types.count(topic)) << topic << " not in the bag";
    EXPECT_EQ(types[topic], type) << topic;
  }

  double last_clock = 0;
  std::size_t map_cells = 0, tf_messages = 0;
  std::set<std::string> static_frames, tf_frames;
  for (const rosbag::MessageInstance& m : view) {
    if (auto c = m.instantiate<rosgraph_msgs::Clock>()) last_clock = std::max(last_clock, c->clock.toSec());
    if (m.getTopic() == "/experiment/merged_map")
      if (auto g = m.instantiate<nav_msgs::OccupancyGrid>()) {
        EXPECT_EQ(g->header.frame_id, "map");
        map_cells = std::max<std::size_t>(map_cells, g->data.size());
      }
    if (auto t = m.instantiate<tf2_msgs::TFMessage>()) {
      if (m.getTopic() == "/tf") ++tf_messages;
      for (const auto& tf : t->transforms)
        (m.getTopic() == "/tf_static" ? static_frames : tf_frames).insert(tf.header.frame_id + ">" + tf.child_frame_id);
    }
  }
  // the run starts once rosbag has /tf (~wait_for_recorder_s): every update of the 10 s run at
  // 1 Hz is in the bag, not only those after the recorder happened to subscribe
  EXPECT_EQ(tf_messages, 10u);
  EXPECT_NEAR(last_clock, 10.0, 1e-6);
  EXPECT_GT(map_cells, 0u);
  for (const char* a : {"robot_0", "robot_1", "uav_0"}) {
    EXPECT_TRUE(static_frames.count(std::string("map>") + a + "/map")) << a;
    EXPECT_TRUE(tf_frames.count(std::string(a) + "/map>" + a + "/base_link")) << a;
  }
  b.close();
}
