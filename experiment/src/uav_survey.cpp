#include "acslam/experiment/uav_survey.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "acslam/errors.h"
#include "acslam/fs_utils.h"

namespace acslam {
namespace experiment {
namespace {

constexpr char kMagic[] = "acslam-uav-survey 2\n";

uint64_t fnv1a(const std::string& bytes, uint64_t h = 0xcbf29ce484222325ull) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string hex64(uint64_t v) {
  std::ostringstream o;
  o << std::hex << std::setw(16) << std::setfill('0') << v;
  return o.str();
}

// A file's content as "<size> <hash>", or "missing".
std::string contentId(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "missing";
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return std::to_string(bytes.size()) + " " + hex64(fnv1a(bytes));
}

// The running code: every file mapped into the process (the executable, acslam's libraries and
// plugins, OpenCV, OctoMap, ...) by path, size and modification time; a rebuild or an upgrade
// changes it.
std::string codeId() {
  std::ifstream maps("/proc/self/maps");
  std::set<std::string> paths;
  for (std::string line; std::getline(maps, line);) {
    const auto slash = line.find('/');
    if (slash != std::string::npos) paths.insert(line.substr(slash));
  }
  std::string id;
  for (const std::string& p : paths) {
    struct stat st {};
    if (stat(p.c_str(), &st) != 0) continue;
    id += p + " " + std::to_string(st.st_size) + " " + std::to_string(st.st_mtim.tv_sec) + "." +
          std::to_string(st.st_mtim.tv_nsec) + "\n";
  }
  return std::to_string(paths.size()) + " files, " + hex64(fnv1a(id));
}

// Bit-exact text of a double (hex float).
std::string exact(double v) {
  std::ostringstream o;
  o << std::hexfloat << v;
  return o.str();
}

// Binary writer / reader of the survey file (little-endian host layout, the same machine).
struct Writer {
  std::string out;
  template <class T>
  void put(const T& v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void str(const std::string& s) {
    put<uint64_t>(s.size());
    out += s;
  }
};

struct Reader {
  const std::string& in;
  const std::string& path;
  std::size_t at = 0;
  [[noreturn]] void fail(const std::string& why) const {
    throw Error(path + ": not a complete acslam UAV survey file (" + why +
                "); delete it and the next run flies the survey again");
  }
  template <class T>
  T get() {
    if (in.size() - at < sizeof(T)) fail("truncated at byte " + std::to_string(at));
    T v;
    std::memcpy(&v, in.data() + at, sizeof v);
    at += sizeof v;
    return v;
  }
  std::string str(uint64_t max) {
    const auto n = get<uint64_t>();
    if (n > max || in.size() - at < n) fail("a string of " + std::to_string(n) + " bytes at byte " + std::to_string(at));
    std::string s = in.substr(at, n);
    at += n;
    return s;
  }
};

}  // namespace

std::string surveySettingsKey(const Settings& s) {
  // Every setting the survey reads: the cameras (configureCameras: the SLAM rate), the UAVs'
  // SLAM (slamParams) and their flight. A new setting that either reads must be added here
  // (test_uav_survey checks each experiment key against this).
  std::ostringstream o;
  o << "slam_rate " << exact(s.slam_rate) << "\norb_features " << s.orb_features << "\norb_levels " << s.orb_levels
    << "\norb_fast_threshold " << s.orb_fast_threshold << "\nkeyframe_rotation_deg " << exact(s.keyframe_rotation_deg)
    << "\nkeyframe_translation " << exact(s.keyframe_translation) << "\nmap_rebuild_interval "
    << exact(s.map_rebuild_interval) << "\nodom_fusion " << s.odom_fusion << "\nlevel_motion " << s.level_motion << "\nmin_inliers " << s.min_inliers
    << "\nreloc_min_inliers " << s.reloc_min_inliers << "\nguided_radius " << exact(s.guided_radius) << "\nguided_ratio "
    << exact(s.guided_ratio) << "\nguided_max_distance " << s.guided_max_distance << "\ninlier_threshold "
    << exact(s.inlier_threshold) << "\nuav_inlier_threshold " << exact(s.uav_inlier_threshold)
    << "\nloop_information_scale " << exact(s.loop_information_scale) << "\nuav_loop_information_scale "
    << exact(s.uav_loop_information_scale) << "\nuav_depth_icp " << s.uav_depth_icp << "\nloop_icp_information_scale "
    << exact(s.loop_icp_information_scale) << "\nloop_icp_verify " << s.loop_icp_verify << "\ninlier_sigma_px "
    << exact(s.inlier_sigma_px) << "\nlawnmower_spacing " << exact(s.lawnmower_spacing) << "\nuav_speed "
    << exact(s.uav_speed) << "\nuav_hold_heading " << s.uav_hold_heading << "\nuav_offline " << s.uav_offline << "\n";
  return o.str();
}

std::string surveyKey(const std::string& world_file, uint64_t seed, double step_s, const Settings& settings) {
  std::ostringstream o;
  o << surveyFilesKey(world_file) << "seed " << seed << "\nstep " << exact(step_s) << "\n" << surveySettingsKey(settings)
    << "code " << codeId() << "\n";
  return o.str();
}

std::string surveyFilesKey(const std::string& world_file) {
  std::ostringstream o;
  o << "world " << world_file << " " << contentId(world_file) << "\n";
  // the map a world references (key `map:`, relative to the world file) and its image
  try {
    const YAML::Node w = YAML::LoadFile(world_file);
    if (w.IsMap() && w["map"] && w["map"].IsScalar()) {
      std::string map = w["map"].as<std::string>();
      if (!map.empty() && map[0] != '/') map = dirOf(world_file) + "/" + map;
      o << "map " << map << " " << contentId(map) << "\n";
      const YAML::Node m = YAML::LoadFile(map);
      if (m.IsMap() && m["image"] && m["image"].IsScalar()) {
        std::string image = m["image"].as<std::string>();
        if (!image.empty() && image[0] != '/') image = dirOf(map) + "/" + image;
        o << "image " << image << " " << contentId(image) << "\n";
      }
    }
  } catch (const YAML::Exception&) {
    o << "world yaml unreadable\n";  // (the world loader reports it; the content id above differs anyway)
  }
  return o.str();
}

std::string surveyPath(const std::string& dir, const std::string& key) {
  return dir + "/uav_survey_" + hex64(fnv1a(key)) + ".bin";
}

void saveSurvey(const std::string& path, const UavSurvey& survey) {
  Writer w;
  w.out = kMagic;
  w.str(survey.key);
  w.put(survey.survey_s);
  w.put<uint64_t>(survey.uavs.size());
  for (const SurveyedUav& u : survey.uavs) {
    w.str(u.name);
    w.put<int32_t>(u.grid.width());
    w.put<int32_t>(u.grid.height());
    w.put(u.grid.resolution());
    w.put(u.grid.origin().x);
    w.put(u.grid.origin().y);
    w.put(u.grid.origin().yaw);
    w.out.append(reinterpret_cast<const char*>(u.grid.data().data()), u.grid.data().size());
    w.put(u.pose.x);
    w.put(u.pose.y);
    w.put(u.pose.yaw);
    w.put<int32_t>(static_cast<int32_t>(u.state));
    w.put(u.dopt);
    w.put<int32_t>(u.lost_events);
    w.put<int32_t>(u.loop_closures);
    w.put<int32_t>(u.keyframes);
    w.put<uint64_t>(u.ate_err.size());
    for (double e : u.ate_err) w.put(e);
    w.put(u.distance_m);
  }
  w.put(fnv1a(w.out));  // the hash of everything before it: a damaged byte is an error, not a result
  w.out += "end\n";
  writeFileAtomic(path, w.out);
}

UavSurvey loadSurvey(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot read the UAV survey file");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Reader r{bytes, path};
  const std::size_t magic = std::strlen(kMagic);
  if (bytes.compare(0, magic, kMagic) != 0) r.fail("no '" + std::string(kMagic, magic - 1) + "' header");
  const std::size_t tail = sizeof(uint64_t) + 4;  // the payload's hash and "end\n"
  if (bytes.size() < magic + tail || bytes.compare(bytes.size() - 4, 4, "end\n") != 0) r.fail("no end marker");
  uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - tail, sizeof stored);
  if (stored != fnv1a(bytes.substr(0, bytes.size() - tail))) r.fail("its content does not match its checksum");
  r.at = magic;
  UavSurvey s;
  s.key = r.str(1 << 20);
  s.survey_s = r.get<double>();
  const auto n = r.get<uint64_t>();
  if (n > 64) r.fail(std::to_string(n) + " UAVs");
  for (uint64_t k = 0; k < n; ++k) {
    SurveyedUav u;
    u.name = r.str(4096);
    const auto w = r.get<int32_t>(), h = r.get<int32_t>();
    const double res = r.get<double>();
    Pose2D origin;
    origin.x = r.get<double>();
    origin.y = r.get<double>();
    origin.yaw = r.get<double>();
    if (w < 0 || h < 0 || (w > 0 && h > (1 << 30) / w)) r.fail("a grid of " + std::to_string(w) + " x " + std::to_string(h));
    const std::size_t cells = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    if (bytes.size() - r.at < cells) r.fail("truncated in the grid of " + u.name);
    if (!std::isfinite(origin.x) || !std::isfinite(origin.y) || !std::isfinite(origin.yaw))
      r.fail("a non-finite grid origin in the grid of " + u.name);
    if (cells > 0) {
      if (!(res >= 1e-3 && res <= 100.0)) r.fail("grid resolution " + exact(res));
      u.grid = GridMap(w, h, res, origin);
      std::memcpy(u.grid.data().data(), bytes.data() + r.at, cells);
      for (int8_t c : u.grid.data())
        if (c != GridMap::kUnknown && c != GridMap::kFree && c != GridMap::kOccupied) r.fail("a grid cell " + std::to_string(c));
    }
    r.at += cells;
    u.pose.x = r.get<double>();
    u.pose.y = r.get<double>();
    u.pose.yaw = r.get<double>();
    if (!std::isfinite(u.pose.x) || !std::isfinite(u.pose.y) || !std::isfinite(u.pose.yaw)) r.fail("a non-finite pose of " + u.name);
    const auto state = r.get<int32_t>();
    if (state < 0 || state > 2) r.fail("tracking state " + std::to_string(state));
    u.state = static_cast<SlamState>(state);
    u.dopt = r.get<double>();
    u.lost_events = r.get<int32_t>();
    u.loop_closures = r.get<int32_t>();
    u.keyframes = r.get<int32_t>();
    const auto m = r.get<uint64_t>();
    if (m > (bytes.size() - r.at) / sizeof(double)) r.fail(std::to_string(m) + " error samples");
    u.ate_err.resize(m);
    for (double& e : u.ate_err) e = r.get<double>();
    u.distance_m = r.get<double>();
    s.uavs.push_back(std::move(u));
  }
  if (r.at != bytes.size() - tail) r.fail(std::to_string(bytes.size() - tail - r.at) + " unread bytes before the checksum");
  return s;
}

SurveyLock::SurveyLock(const std::string& path) {
  fd_ = ::open((path + ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ >= 0 && ::flock(fd_, LOCK_EX) != 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

SurveyLock::~SurveyLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

}  // namespace experiment
}  // namespace acslam
