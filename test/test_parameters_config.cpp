// Parameter declarations and the strict configuration loader: every error names the file,
// the id, the key and the value; nothing falls back silently.
#include "acslam/config.h"
#include "acslam/errors.h"
#include "test_helpers.h"

using namespace acslam;
using namespace acslam_test;

namespace {

const char* kFile = "test.yaml";

std::string configError(const std::string& yaml, const ConfigOptions& opt = {}) {
  try {
    parseConfig(yaml, kFile, packageCatalog(), opt);
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line expected: " << what;
    EXPECT_EQ(what.rfind(kFile, 0), 0u) << "must start with the file: " << what;
    return what;
  }
  ADD_FAILURE() << "no ConfigError for:\n" << yaml;
  return "";
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST(ParamSpec, RangeCheckAndText) {
  ParamSpec p;
  p.name = "x";
  p.type = ParamType::Double;
  p.min = 0.0;
  p.max = 255.0;
  EXPECT_EQ(p.rangeText(), "[0, 255]");
  EXPECT_EQ(p.check(ParamValue(10.0)), "");
  EXPECT_EQ(p.check(ParamValue(int64_t{3})), "");  // int promoted to double
  EXPECT_TRUE(has(p.check(ParamValue(300.0)), "out of range [0, 255]"));
  EXPECT_TRUE(has(p.check(ParamValue(std::string("a"))), "expected a double"));
  p.max.reset();
  EXPECT_EQ(p.rangeText(), "[0, inf)");
  ParamSpec s;
  s.type = ParamType::String;
  s.choices = {"local", "merged"};
  EXPECT_EQ(s.check(ParamValue(std::string("local"))), "");
  EXPECT_TRUE(has(s.check(ParamValue(std::string("iou"))), "one of {local, merged}"));
}

TEST(PluginCatalog, ReadsPackageDescriptions) {
  const PluginCatalog cat = packageCatalog();
  EXPECT_EQ(cat.typeNames("acslam::FrontierDetector"),
            (std::vector<std::string>{"acslam::OpenCvFrontierDetector", "acslam::RrtFrontierDetector",
                                      "acslam::WavefrontFrontierDetector"}));
  EXPECT_EQ(cat.typeNames("acslam::FrontierFilter"),
            (std::vector<std::string>{"acslam::BlacklistFilter", "acslam::IouFrontierFilter", "acslam::MeanShiftFilter", "acslam::MergePointsFilter",
                                      "acslam::MinSizeFilter", "acslam::PassThroughFilter"}));
  EXPECT_EQ(cat.typeNames("acslam::PathPlanner"), (std::vector<std::string>{"acslam::OmplPlanner"}));
  const auto* d = cat.find("acslam::FrontierFilter", "acslam::MinSizeFilter");
  ASSERT_NE(d, nullptr);
  ASSERT_NE(d->findParam("min_size"), nullptr);
  EXPECT_EQ(std::get<int64_t>(d->findParam("min_size")->default_value), 5);
  EXPECT_FALSE(d->description.empty());
}

TEST(PluginCatalog, BadDeclarationsAreErrors) {
  const std::string dir = makeTempDir();
  auto xml = [](const std::string& param) {
    return "<library path=\"lib/libx\"><class name=\"a::B\" type=\"a::B\" base_class_type=\"acslam::FrontierFilter\">"
           "<description>d</description>" + param + "</class></library>";
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"<param name=\"k\" type=\"float\" default=\"1\"/>", "float"},
      {"<param name=\"k\" type=\"int\" default=\"1.5\"/>", "1.5"},
      {"<param name=\"k\" type=\"int\" default=\"50\" min=\"0\" max=\"10\"/>", "out of range"},
      {"<param name=\"k\" type=\"int\"/>", "no default"},
      {"<param name=\"k\" type=\"int\" default=\"1\"/><param name=\"k\" type=\"int\" default=\"1\"/>", "twice"},
  };
  for (const auto& [param, expect] : cases) {
    writeFile(dir + "/p.xml", xml(param));
    PluginCatalog cat;
    try {
      cat.addXmlFile(dir + "/p.xml");
      ADD_FAILURE() << "accepted " << param;
    } catch (const ConfigError& e) {
      EXPECT_TRUE(has(e.what(), expect)) << e.what();
      EXPECT_TRUE(has(e.what(), "p.xml")) << e.what();
    }
  }
  writeFile(dir + "/broken.xml", "<library><class");
  PluginCatalog cat;
  EXPECT_THROW(cat.addXmlFile(dir + "/broken.xml"), ConfigError);
}

TEST(Config, ValidFileFillsDefaultsAndKeepsOrder) {
  const auto cfg = parseConfig(
      "frontier_detectors: [wf, cv]\n"
      "frontier_filters: [big, pass]\n"
      "wf: {plugin: acslam::WavefrontFrontierDetector, connectivity: 4}\n"
      "cv: {plugin: acslam::OpenCvFrontierDetector, canny_low: 10}\n"
      "big: {plugin: acslam::MinSizeFilter, min_size: 12}\n"
      "pass: {plugin: acslam::PassThroughFilter}\n",
      kFile, packageCatalog());
  ASSERT_EQ(cfg.slot("frontier_detectors").size(), 2u);
  EXPECT_EQ(cfg.slot("frontier_detectors")[0].id, "wf");
  EXPECT_EQ(cfg.slot("frontier_detectors")[1].type, "acslam::OpenCvFrontierDetector");
  const ParamSet& wf = cfg.slot("frontier_detectors")[0].params;
  EXPECT_EQ(wf.getInt("connectivity"), 4);
  EXPECT_DOUBLE_EQ(wf.getDouble("start_search_radius"), 1.0);  // default
  EXPECT_DOUBLE_EQ(cfg.slot("frontier_detectors")[1].params.getDouble("canny_low"), 10.0);  // int -> double
  EXPECT_EQ(cfg.slot("frontier_filters")[0].params.getInt("min_size"), 12);
  EXPECT_EQ(cfg.pluginCount(), 4u);
  EXPECT_EQ(cfg.slot("frontier_detectors")[0].line, 3);
}

TEST(Config, SameTypeTwiceUnderTwoIds) {
  const auto cfg = parseConfig(
      "frontier_filters: [small, large]\n"
      "small: {plugin: acslam::MinSizeFilter, min_size: 2}\n"
      "large: {plugin: acslam::MinSizeFilter, min_size: 50}\n",
      kFile, packageCatalog());
  EXPECT_EQ(cfg.slot("frontier_filters")[1].params.getInt("min_size"), 50);
}

TEST(Config, UnknownPluginTypeListsDeclaredTypes) {
  const std::string e = configError("frontier_detectors: [d]\nd:\n  plugin: acslam::NoSuchDetector\n");
  EXPECT_TRUE(has(e, "test.yaml:3")) << e;
  EXPECT_TRUE(has(e, "'d'")) << e;
  EXPECT_TRUE(has(e, "acslam::NoSuchDetector")) << e;
  EXPECT_TRUE(has(e, "acslam::OpenCvFrontierDetector, acslam::RrtFrontierDetector, acslam::WavefrontFrontierDetector")) << e;
}

TEST(Config, FilterTypeInDetectorSlotIsUnknown) {
  const std::string e = configError("frontier_detectors: [d]\nd: {plugin: acslam::MinSizeFilter}\n");
  EXPECT_TRUE(has(e, "acslam::MinSizeFilter")) << e;
  EXPECT_TRUE(has(e, "acslam::FrontierDetector types")) << e;
}

TEST(Config, MissingPluginKey) {
  const std::string e = configError("frontier_filters: [f]\nf:\n  min_size: 3\n");
  EXPECT_TRUE(has(e, "'f'")) << e;
  EXPECT_TRUE(has(e, "missing 'plugin:'")) << e;
  EXPECT_TRUE(has(e, "acslam::MinSizeFilter")) << e;
}

TEST(Config, DuplicateIds) {
  std::string e = configError(
      "frontier_filters: [f, f]\nf: {plugin: acslam::PassThroughFilter}\n");
  EXPECT_TRUE(has(e, "duplicate id 'f'")) << e;
  e = configError(
      "frontier_filters: [f]\nf: {plugin: acslam::PassThroughFilter}\nf: {plugin: acslam::MinSizeFilter}\n");
  EXPECT_TRUE(has(e, "duplicate id 'f'")) << e;
  EXPECT_TRUE(has(e, "test.yaml:3")) << e;
  e = configError("frontier_filters: [f]\nf: {plugin: acslam::MinSizeFilter, min_size: 2, min_size: 3}\n");
  EXPECT_TRUE(has(e, "duplicate key 'min_size'")) << e;
}

TEST(Config, UnknownParameterListsAcceptedKeys) {
  const std::string e = configError("frontier_filters: [f]\nf:\n  plugin: acslam::MinSizeFilter\n  minsize: 3\n");
  EXPECT_TRUE(has(e, "test.yaml:4")) << e;
  EXPECT_TRUE(has(e, "'f'")) << e;
  EXPECT_TRUE(has(e, "unknown parameter 'minsize' = '3'")) << e;
  EXPECT_TRUE(has(e, "accepted keys: plugin, min_size")) << e;
}

TEST(Config, WrongTypeAndOutOfRange) {
  std::string e = configError("frontier_filters: [f]\nf: {plugin: acslam::MinSizeFilter, min_size: 2.5}\n");
  EXPECT_TRUE(has(e, "parameter 'min_size' = '2.5' expected an int")) << e;
  e = configError("frontier_filters: [f]\nf: {plugin: acslam::MinSizeFilter, min_size: 0}\n");
  EXPECT_TRUE(has(e, "'f'")) << e;
  EXPECT_TRUE(has(e, "parameter 'min_size' = '0' is out of range [1, 1000000]")) << e;
  e = configError("frontier_detectors: [d]\nd: {plugin: acslam::OpenCvFrontierDetector, map: global}\n");
  EXPECT_TRUE(has(e, "'global' is not one of {local, merged, iou}")) << e;
  e = configError("frontier_detectors: [d]\nd: {plugin: acslam::OpenCvFrontierDetector, canny_low: [1, 2]}\n");
  EXPECT_TRUE(has(e, "expected a double, got a list")) << e;
  e = configError("frontier_detectors: [d]\nd: {plugin: acslam::OpenCvFrontierDetector, canny_low: .nan}\n");
  EXPECT_TRUE(has(e, "canny_low")) << e;
}

TEST(Config, YamlSyntaxErrorGivesLine) {
  const std::string e = configError("frontier_filters: [f]\nf:\n  plugin: [acslam::MinSizeFilter\n  min_size: 3\n");
  EXPECT_TRUE(has(e, "YAML syntax error")) << e;
  EXPECT_TRUE(has(e, "test.yaml:")) << e;
}

TEST(Config, StructuralErrors) {
  EXPECT_TRUE(has(configError(""), "empty"));
  EXPECT_TRUE(has(configError("- a\n- b\n"), "mapping"));
  EXPECT_TRUE(has(configError("frontier_filters: f\nf: {plugin: acslam::PassThroughFilter}\n"), "must be a list"));
  EXPECT_TRUE(has(configError("frontier_filters: [g]\n"), "id 'g' is listed in 'frontier_filters' but has no block"));
  EXPECT_TRUE(has(configError("frontier_filters: []\nstray: {plugin: acslam::PassThroughFilter}\n"),
                  "key 'stray' is neither a slot nor an id"));
  EXPECT_TRUE(has(configError("frontier_filters: [f]\nf: 3\n"), "block must be a mapping"));
  EXPECT_TRUE(has(configError("goal_allocators: [a, b]\n"), "at most 1"));
  ConfigOptions opt;
  opt.required_slots = {"frontier_detectors"};
  EXPECT_TRUE(has(configError("frontier_filters: []\n", opt), "slot 'frontier_detectors' is missing"));
  EXPECT_TRUE(has(configError("frontier_detectors: []\n", opt), "slot 'frontier_detectors' is empty"));
}

TEST(Config, ExtraSectionsAreLeftToTheCaller) {
  ConfigOptions opt;
  opt.extra_sections = {"executor"};
  const auto cfg = parseConfig("executor: {rate: 1}\nfrontier_filters: []\n", kFile, packageCatalog(), opt);
  EXPECT_EQ(cfg.pluginCount(), 0u);
}

TEST(Config, MissingFile) {
  try {
    loadConfig("/nonexistent/acslam.yaml", packageCatalog());
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(has(e.what(), "/nonexistent/acslam.yaml"));
  }
}

TEST(Config, ShippedConfigIsValid) {
  ConfigOptions opt;
  opt.required_slots = {"frontier_detectors"};
  const auto cfg = loadConfig(sourceDir() + "/config/frontiers.yaml", packageCatalog(), opt);
  EXPECT_EQ(cfg.slot("frontier_detectors").size(), 2u);
  EXPECT_EQ(cfg.slot("frontier_filters").size(), 1u);
}
