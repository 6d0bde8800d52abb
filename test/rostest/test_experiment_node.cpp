// rostest: the experiment nodes of experiment.launch finish their runs and publish ~summary.
// Parameters: ~experiments (list of node names, e.g. [/ours/experiment]), ~min_coverage_ground
// (% of the true free floor the ground robots' maps must have explored), ~duration (the
// simulated seconds each run must report). Each run must end without error, make decisions
// and get some ground robot to a goal.
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <yaml-cpp/yaml.h>

TEST(ExperimentNode, RunsFinishWithTheirSummaries) {
  ros::NodeHandle nh, pnh("~");
  std::vector<std::string> names;
  ASSERT_TRUE(pnh.getParam("experiments", names)) << "~experiments is required";
  double min_cov = 0.0, duration = 0.0, timeout = 600.0;
  pnh.param("min_coverage_ground", min_cov, 0.0);
  pnh.param("duration", duration, 0.0);
  pnh.param("timeout", timeout, 600.0);
  std::map<std::string, std::string> got;
  std::vector<ros::Subscriber> subs;
  for (const auto& n : names)
    subs.push_back(nh.subscribe<std_msgs::String>(n + "/summary", 1, [&got, n](const std_msgs::String::ConstPtr& m) {
      got[n] = m->data;
    }));
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::ok() && got.size() < names.size() && ros::WallTime::now() < end) {
    ros::spinOnce();
    ros::WallDuration(0.1).sleep();
  }
  for (const auto& n : names) {
    SCOPED_TRACE(n);
    ASSERT_TRUE(got.count(n)) << "no summary within " << timeout << " s";
    const YAML::Node s = YAML::Load(got[n]);
    ASSERT_FALSE(s["error"]) << s["error"].as<std::string>();
    EXPECT_NEAR(s["duration_s"].as<double>(), duration, 1e-6);
    EXPECT_GT(s["decision_cycles"].as<long>(), 0);
    EXPECT_GE(s["coverage_ground_pct"].as<double>(), min_cov);
    int reached = 0;
    for (const auto& kv : s["goals_reached"]) reached += kv.second.as<int>();
    EXPECT_GT(reached, 0) << "no ground robot reached a goal";
    for (const auto& kv : s["ate_rmse_m"]) EXPECT_TRUE(std::isfinite(kv.second.as<double>())) << kv.first.as<std::string>();
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_experiment_node");
  return RUN_ALL_TESTS();
}
