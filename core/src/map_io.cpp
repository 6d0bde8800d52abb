#include "acslam/map_io.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <yaml-cpp/yaml.h>

#include "acslam/errors.h"
#include "acslam/fs_utils.h"

namespace acslam {
namespace {

std::string resolve(const std::string& base_dir, const std::string& p) {
  if (!p.empty() && p[0] == '/') return p;
  return base_dir + "/" + p;
}

[[noreturn]] void fail(const std::string& file, const std::string& msg) {
  throw MapError("map " + file + ": " + msg);
}

template <typename T>
T scalar(const YAML::Node& root, const std::string& file, const std::string& key, bool required,
         const T& fallback) {
  const YAML::Node n = root[key];
  if (!n) {
    if (required) fail(file, "missing key '" + key + "'");
    return fallback;
  }
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    fail(file, "key '" + key + "' has invalid value '" + YAML::Dump(n) + "'");
  }
}

bool readBool(const YAML::Node& root, const std::string& file, const std::string& key) {
  const YAML::Node n = root[key];
  if (!n) return false;
  if (!n.IsScalar()) fail(file, "key '" + key + "' must be 0/1 or true/false");
  const std::string s = n.Scalar();
  if (s == "0" || s == "false" || s == "False") return false;
  if (s == "1" || s == "true" || s == "True") return true;
  fail(file, "key '" + key + "' has invalid value '" + s + "' (expected 0/1 or true/false)");
}

}  // namespace

GridMap loadMap(const std::string& yaml_path, MapMetadata* meta_out) {
  std::ifstream in(yaml_path);
  if (!in) fail(yaml_path, "cannot open file (missing or unreadable)");
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::ParserException& e) {
    fail(yaml_path, "YAML syntax error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) fail(yaml_path, "expected a YAML mapping with keys image, resolution, origin");

  MapMetadata meta;
  meta.yaml_path = yaml_path;
  const std::string image = scalar<std::string>(root, yaml_path, "image", true, "");
  if (image.empty()) fail(yaml_path, "key 'image' is empty");
  meta.image_path = resolve(dirOf(yaml_path), image);
  meta.resolution = scalar<double>(root, yaml_path, "resolution", true, 0.0);
  if (!(meta.resolution > 0.0) || !std::isfinite(meta.resolution)) {
    std::ostringstream os;
    os << "key 'resolution' = " << meta.resolution << " must be > 0";
    fail(yaml_path, os.str());
  }
  const YAML::Node origin = root["origin"];
  if (!origin) fail(yaml_path, "missing key 'origin'");
  if (!origin.IsSequence() || origin.size() != 3)
    fail(yaml_path, "key 'origin' must be [x, y, yaw], got '" + YAML::Dump(origin) + "'");
  try {
    meta.origin = {origin[0].as<double>(), origin[1].as<double>(), origin[2].as<double>()};
  } catch (const YAML::Exception&) {
    fail(yaml_path, "key 'origin' must hold three numbers, got '" + YAML::Dump(origin) + "'");
  }
  meta.negate = readBool(root, yaml_path, "negate");
  meta.occupied_thresh = scalar<double>(root, yaml_path, "occupied_thresh", false, 0.65);
  meta.free_thresh = scalar<double>(root, yaml_path, "free_thresh", false, 0.196);
  meta.mode = scalar<std::string>(root, yaml_path, "mode", false, "trinary");
  if (meta.mode != "trinary" && meta.mode != "scale" && meta.mode != "raw")
    fail(yaml_path, "key 'mode' = '" + meta.mode + "' is not one of trinary, scale, raw");
  if (!(meta.free_thresh >= 0.0 && meta.free_thresh <= 1.0))
    fail(yaml_path, "key 'free_thresh' = " + std::to_string(meta.free_thresh) + " is out of range [0, 1]");
  if (!(meta.occupied_thresh >= 0.0 && meta.occupied_thresh <= 1.0))
    fail(yaml_path, "key 'occupied_thresh' = " + std::to_string(meta.occupied_thresh) +
                        " is out of range [0, 1]");
  if (meta.free_thresh > meta.occupied_thresh)
    fail(yaml_path, "free_thresh " + std::to_string(meta.free_thresh) + " > occupied_thresh " +
                        std::to_string(meta.occupied_thresh));

  // Decode from memory so that OpenCV does not print its own warnings for a bad file.
  std::ifstream img_in(meta.image_path, std::ios::binary);
  if (!img_in) fail(yaml_path, "image '" + meta.image_path + "' (key 'image') is missing or unreadable");
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(img_in)), std::istreambuf_iterator<char>());
  cv::Mat img;
  if (!bytes.empty()) {
    const auto level = cv::utils::logging::getLogLevel();
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
    try {
      img = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception&) {
      img.release();
    }
    cv::utils::logging::setLogLevel(level);
  }
  if (img.empty() || img.cols <= 0 || img.rows <= 0)
    fail(yaml_path, "image '" + meta.image_path + "' is corrupt or not a PGM/PNG image");
  if (img.depth() == CV_16U) img.convertTo(img, CV_8U, 1.0 / 257.0);
  if (img.depth() != CV_8U) fail(yaml_path, "image '" + meta.image_path + "' has an unsupported pixel depth");

  const int channels = img.channels();
  // map_server averages the colour channels; an alpha channel (4 channels, or gray + alpha)
  // is not part of the average.
  const int color_channels = (channels == 4 || channels == 2) ? channels - 1 : channels;
  const bool has_alpha = channels == 4 || channels == 2;

  GridMap map(img.cols, img.rows, meta.resolution, meta.origin);
  for (int r = 0; r < img.rows; ++r) {
    const unsigned char* row = img.ptr<unsigned char>(r);
    const int gy = img.rows - 1 - r;
    for (int c = 0; c < img.cols; ++c) {
      const unsigned char* p = row + c * channels;
      double sum = 0.0;
      for (int k = 0; k < color_channels; ++k) sum += p[k];
      double avg = sum / color_channels;
      const double alpha = has_alpha ? p[channels - 1] / 255.0 : 1.0;
      if (meta.negate) avg = 255.0 - avg;
      int8_t value;
      if (meta.mode == "raw") {
        value = static_cast<int8_t>(avg > 127 ? 127 : avg);  // int8 range, as OccupancyGrid
      } else {
        const double occ = (255.0 - avg) / 255.0;
        if (occ > meta.occupied_thresh) {
          value = 100;
        } else if (occ < meta.free_thresh) {
          value = 0;
        } else if (meta.mode == "trinary" || alpha < 1.0) {
          value = -1;
        } else {
          const double ratio = (occ - meta.free_thresh) / (meta.occupied_thresh - meta.free_thresh);
          value = static_cast<int8_t>(1 + 98 * ratio);
        }
      }
      map.set(c, gy, value);
    }
  }
  if (meta_out) *meta_out = meta;
  return map;
}

void saveMap(const GridMap& map, const std::string& base_path) {
  cv::Mat img(map.height(), map.width(), CV_8UC1);
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      const int8_t v = map.at(x, y);
      unsigned char g = 205;
      if (v == 0) g = 254;
      else if (v >= 65) g = 0;
      else if (v > 0) g = static_cast<unsigned char>(254 - v * 254 / 100);
      img.at<unsigned char>(map.height() - 1 - y, x) = g;
    }
  }
  const std::string pgm = base_path + ".pgm";
  if (!cv::imwrite(pgm, img)) throw MapError("cannot write map image " + pgm);
  std::ofstream out(base_path + ".yaml");
  if (!out) throw MapError("cannot write map file " + base_path + ".yaml");
  const auto slash = pgm.find_last_of('/');
  out << "image: " << (slash == std::string::npos ? pgm : pgm.substr(slash + 1)) << "\n"
      << "resolution: " << map.resolution() << "\n"
      << "origin: [" << map.origin().x << ", " << map.origin().y << ", " << map.origin().yaw << "]\n"
      << "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
}

}  // namespace acslam
