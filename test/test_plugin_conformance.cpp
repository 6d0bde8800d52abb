// Conformance suite: every plugin declared in plugin_descriptions/ is found by pluginlib,
// created through it, initialized with its declared defaults, and run on an empty map and on
// a real map without error. A declared plugin of an interface without a runner here fails.
#include <set>

#include <cmath>

#include "acslam/errors.h"
#include "acslam/map_io.h"
#include "acslam/map_tools.h"
#include "acslam/ros/plugin_host.h"
#include "test_helpers.h"

using namespace acslam;
using namespace acslam_test;

namespace {

struct Maps {
  GridMap unknown{40, 30, 0.05};  // nothing known yet
  GridMap zero;                   // no cells at all
  GridMap house;                  // partial view of the real house
  Point2D start{0.0, 0.0};
  Maps() { house = revealFrom(loadMap(houseMap()), start, 4.0); }
};

ExplorationContext contextFor(const GridMap& m, const Point2D& robot) {
  ExplorationContext ctx;
  RobotState r;
  r.name = "robot_0";
  r.pose = {robot.x, robot.y, 0.0};
  r.local_map = &m;
  r.slam_state = SlamState::Ok;
  ctx.robots.push_back(r);
  ctx.merged_map = &m;
  ctx.iou_map = &m;
  return ctx;
}

class Conformance : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    host_ = new PluginHost();
    maps_ = new Maps();
  }
  static void TearDownTestSuite() {
    delete maps_;
    delete host_;
  }
  static PluginHost* host_;
  static Maps* maps_;
};
PluginHost* Conformance::host_ = nullptr;
Maps* Conformance::maps_ = nullptr;

}  // namespace

TEST_F(Conformance, PluginlibFindsEveryDeclaredPlugin) {
  const PluginCatalog direct = packageCatalog();
  std::size_t n = 0;
  for (const auto& base : direct.baseClasses()) {
    for (const auto& type : direct.typeNames(base)) {
      ++n;
      EXPECT_NE(host_->catalog().find(base, type), nullptr) << type << " not found through pluginlib";
    }
  }
  EXPECT_GE(n, 4u);
  for (const auto& base : host_->catalog().baseClasses()) {
    bool known = false;
    for (const auto& s : standardSlots()) known |= s.base_class == base;
    EXPECT_TRUE(known) << "plugins declared for unknown interface " << base;
  }
}

TEST_F(Conformance, EveryPluginRunsWithDefaultsOnEmptyAndRealMaps) {
  // Reference frontiers for the filters, from a detector created through pluginlib too.
  auto ref = host_->create("acslam::FrontierDetector", "acslam::WavefrontFrontierDetector");
  ref->initialize("reference", host_->catalog().find("acslam::FrontierDetector",
                                                      "acslam::WavefrontFrontierDetector")->defaults());
  const ExplorationContext house_ctx = contextFor(maps_->house, maps_->start);
  const Frontiers house_frontiers = static_cast<FrontierDetector*>(ref.get())->detect(house_ctx);
  ASSERT_FALSE(house_frontiers.empty());

  std::size_t ran = 0;
  for (const auto& slot : standardSlots()) {
    for (const auto* d : host_->catalog().forBase(slot.base_class)) {
      SCOPED_TRACE(d->type);
      auto plugin = host_->create(slot.base_class, d->type);
      ASSERT_TRUE(plugin);
      EXPECT_FALSE(plugin->initialized());
      ASSERT_NO_THROW(plugin->initialize("conformance", d->defaults()));
      EXPECT_EQ(plugin->id(), "conformance");
      for (const GridMap* m : {&maps_->unknown, &maps_->zero, &maps_->house}) {
        const ExplorationContext ctx = contextFor(*m, maps_->start);
        if (slot.base_class == "acslam::FrontierDetector") {
          auto* det = static_cast<FrontierDetector*>(plugin.get());
          Frontiers out;
          ASSERT_NO_THROW(out = det->detect(ctx));
          if (m != &maps_->house) EXPECT_TRUE(out.empty()) << "frontiers on a map with nothing known";
          else EXPECT_FALSE(out.empty()) << "no frontier on the partially known house";
          for (const auto& f : out) EXPECT_EQ(f.source, "conformance");
        } else if (slot.base_class == "acslam::FrontierFilter") {
          auto* fil = static_cast<FrontierFilter*>(plugin.get());
          Frontiers out;
          ASSERT_NO_THROW(out = fil->filter(ctx, {}));
          // only a filter that adds points of its own (the IoU map's frontiers) may return some
          if (d->type != "acslam::IouFrontierFilter") {
            EXPECT_TRUE(out.empty());
          }
          ASSERT_NO_THROW(out = fil->filter(ctx, m == &maps_->house ? house_frontiers : Frontiers{}));
        } else if (slot.base_class == "acslam::UtilityFunction") {
          auto* u = static_cast<UtilityFunction*>(plugin.get());
          std::vector<GoalCandidate> c;
          for (const auto& f : house_frontiers) c.push_back({f, {}, true});
          ASSERT_NO_THROW(u->score(ctx, c));
          for (const auto& g : c) EXPECT_FALSE(std::isnan(g.utility));
        } else if (slot.base_class == "acslam::GoalAllocator") {
          auto* a = static_cast<GoalAllocator*>(plugin.get());
          std::vector<GoalCandidate> c;
          for (std::size_t k = 0; k < house_frontiers.size(); ++k) c.push_back({house_frontiers[k], {}, true, double(k)});
          std::vector<GoalAssignment> out;
          ASSERT_NO_THROW(out = a->allocate(ctx, {c}));
          ASSERT_EQ(out.size(), 1u);
          ASSERT_TRUE(out[0].goal);  // the first request always gets a goal
          bool among = false;
          for (const auto& g : c) among |= distance(g.frontier.point, *out[0].goal) < 1e-9;
          EXPECT_TRUE(among);
          ASSERT_NO_THROW(out = a->allocate(ctx, {{}}));
          EXPECT_FALSE(out[0].goal);
        } else if (slot.base_class == "acslam::RelocalizationPolicy") {
          auto* r = static_cast<RelocalizationPolicy*>(plugin.get());
          ExplorationContext lost = ctx;
          lost.robots[0].slam_state = SlamState::Lost;
          lost.saved_goals = {{maps_->start.x + 2.0, maps_->start.y}};
          ASSERT_NO_THROW(r->decide(ctx));
          ASSERT_NO_THROW(r->decide(lost));
        } else if (slot.base_class == "acslam::PathPlanner") {
          auto* pl = static_cast<PathPlanner*>(plugin.get());
          PlanResult res;
          const Pose2D s0{maps_->start.x, maps_->start.y, 0.0};
          ASSERT_NO_THROW(res = pl->plan(*m, s0, s0));
          if (m == &maps_->house) {
            const Point2D g = house_frontiers.front().point;
            ASSERT_NO_THROW(res = pl->plan(*m, s0, {g.x, g.y, 0}));
            EXPECT_EQ(res.status, PlanStatus::Solved) << toString(res.status);
            if (res.ok()) {
              EXPECT_NEAR(res.path.front().x, maps_->start.x, 1e-9);
              EXPECT_LT(distance(res.path.back().position(), g), 0.6);
            }
          }
        } else {
          ADD_FAILURE() << "no conformance runner for interface " << slot.base_class;
        }
      }
      ++ran;
    }
  }
  EXPECT_GE(ran, 4u);
}

TEST_F(Conformance, LoadsTheShippedConfiguration) {
  ConfigOptions opt;
  opt.required_slots = {"frontier_detectors"};
  const auto cfg = loadConfig(sourceDir() + "/config/frontiers.yaml", host_->catalog(), opt);
  LoadedPlugins p = host_->load(cfg);
  EXPECT_EQ(p.summary, (std::vector<std::string>{"opencv=acslam::OpenCvFrontierDetector",
                                                 "wavefront=acslam::WavefrontFrontierDetector",
                                                 "min_size=acslam::MinSizeFilter"}));
  ASSERT_EQ(p.detectors.size(), 2u);
  EXPECT_TRUE(p.detectors[0]->initialized());
  EXPECT_EQ(p.filters[0]->parameters().getInt("min_size"), 10);
}

TEST_F(Conformance, CreatingAnUndeclaredTypeNamesIt) {
  try {
    host_->create("acslam::FrontierDetector", "acslam::NoSuchDetector");
    FAIL() << "created an undeclared type";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("acslam::NoSuchDetector"), std::string::npos) << e.what();
  }
}
