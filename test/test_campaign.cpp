// Campaigns (scripts/campaign.py) and their report (scripts/report.py) end to end on a tiny
// campaign: every file of the report, resume after a kill (finished runs kept and skipped, the
// unfinished one redone), a failing run recorded without stopping the others, the Slurm script.
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "test_helpers.h"

using namespace acslam_test;

namespace {

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string env() {
  return std::string("ACSLAM_EXPERIMENT=") + ACSLAM_EXPERIMENT_CLI + " ACSLAM_SIM_CLI=" + ACSLAM_SIM_CLI + " ";
}

std::string campaign() { return env() + "/usr/bin/python3 " + sourceDir() + "/scripts/campaign.py"; }

long mtimeNs(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return -1;
  return st.st_mtim.tv_sec * 1000000000L + st.st_mtim.tv_nsec;
}

bool isDir(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

}  // namespace

TEST(Campaign, TinyCampaignReportAndResume) {
  const std::string dir = makeTempDir() + "/c";
  const std::string args = " run --worlds two_rooms --methods ours,dcm --seed-list 1,2 --duration 60 -j 2 --out " + dir;
  auto r = runCommand(campaign() + args);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "4 to run")) << r.out;
  EXPECT_TRUE(has(r.out, "4/4 runs, 0 failed")) << r.out;
  for (const char* m : {"ours", "dcm"})
    for (const char* s : {"seed_1", "seed_2"})
      for (const char* f : {"summary.json", "timeseries.csv", "goals.csv", "map.png", "merged_map.yaml", "log.txt"})
        EXPECT_TRUE(fileExists(dir + "/two_rooms/" + m + "/" + s + "/" + f)) << m << "/" << s << "/" << f;
  EXPECT_TRUE(fileExists(dir + "/campaign.json"));
  // the UAV's survey, once per world and seed: of the two methods of a seed (started together,
  // the second waits for the first's survey) one flew it and one read it
  EXPECT_EQ(runCommand("ls " + dir + "/uav_surveys/uav_survey_*.bin | wc -l").out, "2\n");
  for (const char* s : {"seed_1", "seed_2"}) {
    int reused = 0;
    for (const char* m : {"ours", "dcm"})
      reused += has(readFile(dir + "/two_rooms/" + m + "/" + s + "/summary.json"), "\"uav_survey_reused\": true");
    EXPECT_EQ(reused, 1) << s;
  }

  r = runCommand("/usr/bin/python3 " + sourceDir() + "/scripts/report.py " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  for (const char* f : {"report.md", "coverage.png", "iou_area.png", "frontiers.png", "dopt.png", "goals.png"})
    EXPECT_TRUE(fileExists(dir + "/report/" + f)) << f;
  const std::string md = readFile(dir + "/report/report.md");
  for (const char* part : {"## Map quality", "## Re-localizations per run and robot", "## Coverage (%) of the ground robots at 1 min",
                           "## Time to 90 % ground coverage", "| two_rooms | ours - dcm | SSIM | 2 |", "| two_rooms | ours | 2 | 0 | 1,2 |",
                           "## Trajectory error per run and agent", "| two_rooms | ours - dcm | ATE ground (m) | 2 |"})
    EXPECT_TRUE(has(md, part)) << part << "\n" << md;

  // again: nothing to run, the finished runs untouched
  const long before = mtimeNs(dir + "/two_rooms/ours/seed_1/summary.json");
  r = runCommand(campaign() + args);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "4 finished already, 0 to run")) << r.out;
  EXPECT_EQ(mtimeNs(dir + "/two_rooms/ours/seed_1/summary.json"), before);

  // a longer list, killed (SIGKILL) while its first new run is in progress
  const std::string more = " run --worlds two_rooms --methods ours --seed-list 1,2,3 --duration 60 -j 1 --out " + dir;
  r = runCommand("(" + campaign() + more + " > " + dir + "/killed.log 2>&1 & echo $! > " + dir + "/pid)");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  bool partial = false;
  for (int k = 0; k < 300 && !partial; ++k) {  // until the run's temporary folder exists
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    partial = runCommand("ls -a " + dir + "/two_rooms/ours | grep -q '^.partial.seed_3'").exit_code == 0;
  }
  ASSERT_TRUE(partial) << readFile(dir + "/killed.log");
  runCommand("kill -9 $(cat " + dir + "/pid)");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_FALSE(isDir(dir + "/two_rooms/ours/seed_3"));  // nothing unfinished looks finished
  r = runCommand(campaign() + more);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "2 finished already, 1 to run")) << r.out;
  EXPECT_EQ(mtimeNs(dir + "/two_rooms/ours/seed_1/summary.json"), before);
  EXPECT_TRUE(fileExists(dir + "/two_rooms/ours/seed_3/summary.json"));
  EXPECT_EQ(runCommand("ls -a " + dir + "/two_rooms/ours | grep -q partial").exit_code, 1) << "stale temporary folder left";
}

TEST(Campaign, FailingRunIsRecordedAndOthersFinish) {
  const std::string dir = makeTempDir();
  writeFile(dir + "/bad.yaml", "frontier_detectors: [o]\ngoal_allocators: [g]\npath_planners: [p]\n"
                               "o: {plugin: acslam::OpenCvFrontierDetector}\ng: {plugin: acslam::GreedyAllocator}\n"
                               "p: {plugin: acslam::OmplPlanner}\nexecutor: {max_speed: 3}\n");
  auto r = runCommand(campaign() + " run --worlds two_rooms --methods " + dir + "/bad.yaml,dcm --seeds 1 --duration 20 "
                      "--no-oracle --out " + dir + "/c");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_TRUE(has(r.out, "two_rooms/bad/1 failed: exit 2")) << r.out;
  EXPECT_TRUE(has(r.out, "executor.max_speed = '3'")) << r.out;
  EXPECT_TRUE(fileExists(dir + "/c/two_rooms/bad/seed_1.failed/error.txt"));
  EXPECT_FALSE(isDir(dir + "/c/two_rooms/bad/seed_1"));
  EXPECT_TRUE(fileExists(dir + "/c/two_rooms/dcm/seed_1/summary.json"));
  // bad arguments: exit 2, one line naming the value
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--worlds nosuch --methods ours", "unknown world 'nosuch'"},
      {"--worlds two_rooms --methods nosuch", "unknown method 'nosuch'"},
      {"--worlds two_rooms --methods ours --seeds 0", "--seeds 0"},
      {"--worlds two_rooms --methods ours --duration -5", "--duration -5"},
      {"--worlds two_rooms --methods ours -j 0", "-j 0"},
      {"--worlds two_rooms --methods ours --probe-duration -1", "--probe-duration -1"}};
  for (const auto& [a, needle] : cases) {
    r = runCommand(campaign() + " run " + a + " --out " + dir + "/c2");
    EXPECT_EQ(r.exit_code, 2) << a << "\n" << r.out;
    EXPECT_TRUE(has(r.out, needle)) << needle << "\n" << r.out;
  }
  r = runCommand("/usr/bin/python3 " + sourceDir() + "/scripts/report.py " + dir + "/empty_nothing");
  EXPECT_EQ(r.exit_code, 2) << r.out;
}

// --probe-duration: a fixed reference run timed alone before the first run and after the last,
// so that campaigns on a machine whose speed drifts can be compared; BENCH carries both.
TEST(Campaign, MachineProbeTimesAReferenceRunBeforeAndAfter) {
  const std::string dir = makeTempDir();
  auto r = runCommand(campaign() + " run --worlds two_rooms --methods dcm --seeds 1 --duration 5 --no-oracle --bench "
                      "--probe-duration 5 --out " + dir + "/c");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "machine probe before (house, ours, seed 1, 5 s alone)")) << r.out;
  EXPECT_TRUE(has(r.out, "machine probe after")) << r.out;
  const std::size_t at = r.out.find("BENCH ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::string bench = r.out.substr(at);
  const std::size_t p = bench.find("\"probe_s\": [");
  ASSERT_NE(p, std::string::npos) << bench;
  double before = 0, after = 0;
  ASSERT_EQ(std::sscanf(bench.c_str() + p, "\"probe_s\": [%lf, %lf]", &before, &after), 2) << bench;
  EXPECT_GT(before, 0.0);
  EXPECT_GT(after, 0.0);
  EXPECT_TRUE(fileExists(dir + "/c/two_rooms/dcm/seed_1/summary.json"));
  // the probe leaves nothing behind in the campaign folder
  EXPECT_FALSE(isDir(dir + "/c/house"));
}

TEST(Campaign, SlurmScriptRunsOneTaskLocally) {
  const std::string dir = makeTempDir();
  auto r = runCommand(campaign() + " run --worlds two_rooms --methods ours,dcm --seeds 3 --duration 15 --out " + dir +
                      "/c --slurm " + dir + "/job.sh");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "6 array tasks")) << r.out;
  const std::string script = readFile(dir + "/job.sh");
  EXPECT_TRUE(has(script, "#SBATCH --array=0-5")) << script;
  EXPECT_EQ(runCommand("bash -n " + dir + "/job.sh").exit_code, 0);
  // task 3 = dcm, seed 2 (seed by seed, then worlds, then methods); the workspace comes from the environment
  r = runCommand(env() + "SLURM_ARRAY_TASK_ID=3 bash " + dir + "/job.sh");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(fileExists(dir + "/c/two_rooms/dcm/seed_2/summary.json")) << r.out;
  EXPECT_FALSE(isDir(dir + "/c/two_rooms/ours"));
  r = runCommand(env() + "SLURM_ARRAY_TASK_ID=3 bash " + dir + "/job.sh");  // resubmitted: skipped
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "finished already")) << r.out;
}

TEST(Soak, FindsCrashesHangsNansStuckRobotsAndLowCoverage) {
  const std::string dir = makeTempDir();
  const std::string soak = "/usr/bin/python3 " + sourceDir() + "/scripts/soak.py";
  // a real short soak: one generated world, one preset
  auto r = runCommand(env() + soak + " --runs 1 --duration 20 --methods dcm --out " + dir + "/real");
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.out;
  EXPECT_TRUE(has(r.out, "BENCH {\"runs\": 1, \"crashes\": 0, \"hangs\": 0, \"nans\": 0, \"stuck\": 0")) << r.out;
  EXPECT_TRUE(fileExists(dir + "/real/worlds/random_1.yaml"));
  EXPECT_TRUE(fileExists(dir + "/real/soak.json"));
  // stand-ins for the experiment that crash (SIGSEGV) and hang
  writeFile(dir + "/crash.sh", "#!/bin/sh\nkill -SEGV $$\n");
  writeFile(dir + "/hang.sh", "#!/bin/sh\nsleep 30\n");
  runCommand("chmod +x " + dir + "/crash.sh " + dir + "/hang.sh");
  r = runCommand("ACSLAM_EXPERIMENT=" + dir + "/crash.sh ACSLAM_SIM_CLI=" + ACSLAM_SIM_CLI + " " + soak +
                 " --runs 2 --duration 20 --out " + dir + "/crash");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_TRUE(has(r.out, "\"crashes\": 2")) << r.out;
  r = runCommand("ACSLAM_EXPERIMENT=" + dir + "/hang.sh ACSLAM_SIM_CLI=" + ACSLAM_SIM_CLI + " " + soak +
                 " --runs 1 --timeout 1 --out " + dir + "/hang");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_TRUE(has(r.out, "\"hangs\": 1")) << r.out;
  // the checks on a hand-made run: robot_0 holds a goal without moving for 65 s; a NaN; 50 % coverage
  const std::string run = dir + "/made";
  runCommand("mkdir -p " + run);
  std::string csv = "t,robot_0_mode,robot_0_true_x,robot_0_true_y,robot_1_mode,robot_1_true_x,robot_1_true_y\n";
  for (int k = 0; k <= 14; ++k) {
    const std::string t = std::to_string(5 * k);
    csv += t + ",exploring,1.0,1.0," + (k % 2 ? "idle" : "exploring") + ",2.0,2.0\n";  // robot_1: idle in between
  }
  writeFile(run + "/timeseries.csv", csv);
  writeFile(run + "/summary.json", "{\"coverage_ground_pct\": 50.0, \"dopt_final\": {\"robot_0\": nan}}\n");
  r = runCommand("cd " + sourceDir() + "/scripts && /usr/bin/python3 -c \"import soak; print(soak.check('" + run + "'))\"");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "'stuck': 'robot_0 at t = 0 s'")) << r.out;
  EXPECT_FALSE(has(r.out, "robot_1 at")) << r.out;
  EXPECT_TRUE(has(r.out, "'nan': \"summary.json holds 'nan'\"")) << r.out;
  EXPECT_TRUE(has(r.out, "'low_coverage': 'ground coverage 50.0 %'")) << r.out;
}
