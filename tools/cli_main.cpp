// acslam_cli: the compiled half of scripts/acslam (plugins, frontiers). Every failure is one
// line on stderr and a non-zero exit: 2 for bad input (arguments, configuration, map),
// 1 for anything else.

#include <cerrno>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "acslam/config.h"
#include "acslam/errors.h"
#include "acslam/fs_utils.h"
#include "acslam/frontier_pipeline.h"
#include "acslam/map_io.h"
#include "acslam/map_tools.h"
#include "acslam/ros/plugin_host.h"

namespace {

struct UsageError : acslam::Error {
  using acslam::Error::Error;
};

void usage() {
  std::cerr << "usage: acslam_cli plugins\n"
               "       acslam_cli frontiers --map MAP.yaml --config FILE [--start X Y] [--radius R] [--out DIR]\n";
}

double parseDouble(const std::string& flag, const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v)) throw UsageError(flag + ": '" + s + "' is not a number");
  return v;
}


int cmdPlugins() {
  acslam::PluginHost host;
  const auto& cat = host.catalog();
  for (const auto& slot : acslam::standardSlots()) {
    std::cout << slot.base_class << "  (YAML slot '" << slot.key << "': " << slot.description << ")\n";
    const auto plugins = cat.forBase(slot.base_class);
    if (plugins.empty()) std::cout << "  (no plugin declared yet)\n";
    for (const auto* d : plugins) {
      std::cout << "  " << d->type << "\n      " << d->description << "\n";
      if (d->params.empty()) std::cout << "      parameters: none\n";
      for (const auto& p : d->params) {
        std::cout << "      " << std::left << std::setw(20) << p.name << std::setw(8) << acslam::toString(p.type)
                  << "default " << std::setw(9) << acslam::formatValue(p.default_value) << " range "
                  << std::setw(34) << p.rangeText() << p.description << "\n";
      }
    }
    std::cout << "\n";
  }
  std::cout << cat.size() << " plugins declared\n";
  return 0;
}

acslam::Point2D defaultStart(const acslam::GridMap& map) {
  // The free cell nearest the centre of the free space's bounding box.
  int x0 = map.width(), y0 = map.height(), x1 = -1, y1 = -1;
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x)
      if (map.at(x, y) == 0) {
        x0 = std::min(x0, x); x1 = std::max(x1, x);
        y0 = std::min(y0, y); y1 = std::max(y1, y);
      }
  if (x1 < 0) throw acslam::MapError("the map has no free cell to start from");
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
  double best = std::numeric_limits<double>::infinity();
  acslam::Cell c{};
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (map.at(x, y) == 0) {
        const double d = (x - cx) * (x - cx) + (y - cy) * (y - cy);
        if (d < best) { best = d; c = {x, y}; }
      }
  return map.cellCenter(c);
}

int cmdFrontiers(const std::vector<std::string>& args) {
  std::string map_path, config_path, out_dir = "results/frontiers";
  double radius = 4.0;
  bool have_start = false;
  acslam::Point2D start;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto need = [&](std::size_t n) {
      if (i + n >= args.size()) throw UsageError(a + " needs " + std::to_string(n) + " value(s)");
    };
    if (a == "--map") { need(1); map_path = args[++i]; }
    else if (a == "--config") { need(1); config_path = args[++i]; }
    else if (a == "--out") { need(1); out_dir = args[++i]; }
    else if (a == "--radius") { need(1); radius = parseDouble(a, args[++i]); }
    else if (a == "--start") {
      need(2);
      start.x = parseDouble(a, args[++i]);
      start.y = parseDouble(a, args[++i]);
      have_start = true;
    } else throw UsageError("unknown option '" + a + "'");
  }
  if (map_path.empty()) throw UsageError("--map MAP.yaml is required");
  if (config_path.empty()) throw UsageError("--config FILE is required");
  if (!(radius > 0.0)) throw UsageError("--radius " + std::to_string(radius) + " must be > 0");

  // Validate everything before running anything.
  acslam::PluginHost host;
  acslam::ConfigOptions opt;
  opt.required_slots = {"frontier_detectors"};
  const acslam::PipelineConfig cfg = acslam::loadConfig(config_path, host.catalog(), opt);
  acslam::MapMetadata meta;
  const acslam::GridMap truth = acslam::loadMap(map_path, &meta);
  if (!have_start) start = defaultStart(truth);
  acslam::Cell sc;
  std::ostringstream sp;
  sp << "(" << start.x << ", " << start.y << ")";
  if (!truth.worldToCell(start, &sc)) throw UsageError("--start " + sp.str() + " is outside the map " + map_path);
  if (truth.at(sc) != 0)
    throw UsageError("--start " + sp.str() + " is not in a free cell of " + map_path + " (value " +
                     std::to_string(truth.at(sc)) + ")");
  acslam::makeDirectories(out_dir);
  acslam::LoadedPlugins plugins = host.load(cfg);

  const acslam::GridMap partial = acslam::revealFrom(truth, start, radius);
  acslam::ExplorationContext ctx;
  acslam::RobotState robot;
  robot.name = "robot_0";
  robot.pose = {start.x, start.y, 0.0};
  robot.local_map = &partial;
  ctx.robots.push_back(robot);
  ctx.merged_map = &partial;

  const auto result = acslam::runFrontierPipeline(ctx, plugins.detectorPtrs(), plugins.filterPtrs());

  std::cout << std::fixed << std::setprecision(2);
  std::cout << "map " << map_path << ": " << truth.width() << "x" << truth.height() << " cells at "
            << truth.resolution() << " m, free " << truth.countFree() * truth.cellArea() << " m2\n";
  std::cout << "partial map: radius " << radius << " m around " << sp.str() << ", known free "
            << partial.countFree() * partial.cellArea() << " m2\n";
  std::cout << std::left << std::setw(18) << "stage" << std::setw(10) << "kind" << std::setw(11) << "frontiers"
            << "time_ms\n";
  for (const auto& s : result.stages)
    std::cout << std::setw(18) << s.id << std::setw(10) << s.kind << std::setw(11) << s.frontiers_out << std::setprecision(3)
              << s.ms << std::setprecision(2) << "\n";
  std::cout << "frontiers: detected " << result.detected.size() << ", after filters " << result.filtered.size() << "\n";

  const int scale = std::max(1, 900 / std::max(truth.width(), truth.height()));
  cv::Mat img = acslam::renderMap(partial, scale);
  // Frontiers removed by the filters in orange, kept ones in red; points in blue.
  acslam::drawFrontiers(img, partial, result.detected, cv::Scalar(0, 165, 255), cv::Scalar(255, 128, 0), scale);
  acslam::drawFrontiers(img, partial, result.filtered, cv::Scalar(0, 0, 230), cv::Scalar(200, 0, 0), scale);
  acslam::drawMarker(img, partial, start, cv::Scalar(0, 160, 0), scale);
  const std::string png = out_dir + "/frontiers.png";
  if (!cv::imwrite(png, img)) throw acslam::Error("cannot write " + png);
  acslam::saveMap(partial, out_dir + "/partial_map");
  std::ofstream csv(out_dir + "/frontiers.csv");
  csv << "source,x,y,size,kept\n" << std::setprecision(3);
  for (const auto& f : result.detected) {
    bool kept = false;
    for (const auto& g : result.filtered)
      if (g.point.x == f.point.x && g.point.y == f.point.y && g.source == f.source) kept = true;
    csv << f.source << "," << f.point.x << "," << f.point.y << "," << f.size << "," << (kept ? 1 : 0) << "\n";
  }
  std::cout << "wrote " << png << ", " << out_dir << "/frontiers.csv, " << out_dir << "/partial_map.yaml\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    usage();
    return 2;
  }
  const std::string cmd = args[0];
  args.erase(args.begin());
  try {
    if (cmd == "plugins") return cmdPlugins();
    if (cmd == "frontiers") return cmdFrontiers(args);
    usage();
    return 2;
  } catch (const UsageError& e) {
    std::cerr << "acslam " << cmd << ": error: " << e.what() << "\n";
    return 2;
  } catch (const acslam::ConfigError& e) {
    std::cerr << "acslam " << cmd << ": config error: " << e.what() << "\n";
    return 2;
  } catch (const acslam::MapError& e) {
    std::cerr << "acslam " << cmd << ": map error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "acslam " << cmd << ": error: " << e.what() << "\n";
    return 1;
  }
}
