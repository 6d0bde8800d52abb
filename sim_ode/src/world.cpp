#include "acslam/sim/world.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "acslam/fs_utils.h"

namespace acslam {
namespace sim {

double CameraSpec::fx() const { return 0.5 * width / std::tan(0.5 * hfov_deg * M_PI / 180.0); }

bool Box::containsXY(double x, double y, double margin) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double dx = x - center[0], dy = y - center[1];
  const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
  return std::fabs(lx) <= 0.5 * size[0] + margin && std::fabs(ly) <= 0.5 * size[1] + margin;
}

namespace {

std::string show(const YAML::Node& n) {
  if (!n || n.IsNull()) return "(empty)";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  YAML::Emitter e;
  e << YAML::Flow << n;
  return "'" + std::string(e.c_str()) + "'";
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

// Reads one YAML mapping, refusing unknown keys (the message lists the accepted ones).
class Reader {
 public:
  Reader(const std::string& file, const YAML::Node& node, const std::string& path,
         std::vector<std::string> accepted, const std::string& kind = "world")
      : file_(kind + " " + file), node_(node), path_(path), accepted_(std::move(accepted)) {
    if (!node_.IsMap()) fail(path_.empty() ? "the world" : path_, node_, "must be a mapping");
    std::set<std::string> seen;
    for (const auto& kv : node_) {
      if (!kv.first.IsScalar())  // a list or mapping as a key ('{[a]: 1}', '? {a: 1}')
        throw WorldError(file_ + ": line " + std::to_string(kv.first.Mark().line + 1) + ": key " + show(kv.first) +
                         (path_.empty() ? "" : " of " + path_) + " is not a name; accepted keys: " + join(accepted_));
      const std::string k = kv.first.Scalar();
      if (!seen.insert(k).second) fail(key(k), kv.second, "is given twice");
      bool ok = false;
      for (const auto& a : accepted_) ok |= a == k;
      if (!ok)
        throw WorldError(file_ + ": line " + std::to_string(kv.first.Mark().line + 1) + ": unknown key '" +
                         key(k) + "'; accepted keys" + (path_.empty() ? "" : " of " + path_) + ": " + join(accepted_));
    }
  }

  std::string key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }
  bool has(const std::string& k) const { return static_cast<bool>(node_[k]); }
  YAML::Node get(const std::string& k) const { return node_[k]; }

  [[noreturn]] void fail(const std::string& k, const YAML::Node& v, const std::string& why) const {
    const int line = v && v.Mark().line >= 0 ? v.Mark().line + 1 : 0;
    throw WorldError(file_ + (line ? ": line " + std::to_string(line) : std::string()) + ": key '" + k +
                     "' = " + show(v) + " " + why);
  }

  double number(const std::string& k, double def, double lo, double hi, bool required = false) const {
    const YAML::Node v = node_[k];
    if (!v) {
      if (required) throw WorldError(file_ + ": missing key '" + key(k) + "'");
      return def;
    }
    double x = 0;
    if (!v.IsScalar() || !parse(v.Scalar(), &x)) fail(key(k), v, "is not a number");
    if (!(x >= lo && x <= hi)) fail(key(k), v, "is out of range [" + num(lo) + ", " + num(hi) + "]");
    return x;
  }

  int integer(const std::string& k, int def, int lo, int hi) const {
    const YAML::Node v = node_[k];
    if (!v) return def;
    double x = 0;
    if (!v.IsScalar() || !parse(v.Scalar(), &x) || x != std::floor(x)) fail(key(k), v, "is not an integer");
    if (x < lo || x > hi) fail(key(k), v, "is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return static_cast<int>(x);
  }

  bool boolean(const std::string& k, bool def) const {
    const YAML::Node v = node_[k];
    if (!v) return def;
    if (v.IsScalar() && (v.Scalar() == "true" || v.Scalar() == "false")) return v.Scalar() == "true";
    fail(key(k), v, "is not true or false");
  }

  std::string text(const std::string& k, const std::string& def, bool required = false) const {
    const YAML::Node v = node_[k];
    if (!v) {
      if (required) throw WorldError(file_ + ": missing key '" + key(k) + "'");
      return def;
    }
    if (!v.IsScalar() || v.Scalar().empty()) fail(key(k), v, "is not a non-empty string");
    return v.Scalar();
  }

  std::vector<double> vec(const std::string& k, std::size_t n, bool required) const {
    const YAML::Node v = node_[k];
    if (!v) {
      if (required) throw WorldError(file_ + ": missing key '" + key(k) + "'");
      return {};
    }
    if (!v.IsSequence() || v.size() != n) fail(key(k), v, "must be a list of " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (const auto& e : v) {
      double x = 0;
      if (!e.IsScalar() || !parse(e.Scalar(), &x)) fail(key(k), v, "must be a list of " + std::to_string(n) + " numbers");
      out.push_back(x);
    }
    return out;
  }

  static std::string num(double v) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    std::ostringstream os;
    os << v;
    return os.str();
  }

 private:
  static bool parse(const std::string& s, double* out) {
    char* end = nullptr;
    *out = std::strtod(s.c_str(), &end);
    return !s.empty() && *end == '\0' && std::isfinite(*out);
  }

  std::string file_;
  YAML::Node node_;
  std::string path_;
  std::vector<std::string> accepted_;
};

CameraSpec readCamera(const std::string& file, const YAML::Node& n, const std::string& path, CameraSpec c) {
  Reader r(file, n, path,
           {"width", "height", "hfov_deg", "min_range", "max_range", "mount_height", "pitch_deg", "rate_hz", "depth_noise", "blur_sigma"});
  c.width = r.integer("width", c.width, 8, 640);
  c.height = r.integer("height", c.height, 8, 480);
  c.hfov_deg = r.number("hfov_deg", c.hfov_deg, 10.0, 150.0);
  c.min_range = r.number("min_range", c.min_range, 0.01, 100.0);
  c.max_range = r.number("max_range", c.max_range, 0.1, 100.0);
  if (c.min_range >= c.max_range) r.fail(path + ".min_range", n["min_range"], "must be < max_range " + Reader::num(c.max_range));
  c.mount_height = r.number("mount_height", c.mount_height, 0.0, 2.0);
  c.pitch_deg = r.number("pitch_deg", c.pitch_deg, -90.0, 90.0);
  c.rate_hz = r.number("rate_hz", c.rate_hz, 0.1, 100.0);
  c.depth_noise = r.number("depth_noise", c.depth_noise, 0.0, 0.1);
  c.blur_sigma = r.number("blur_sigma", c.blur_sigma, 0.0, 5.0);
  return c;
}

LaserSpec readLaser(const std::string& file, const YAML::Node& n, const std::string& path, LaserSpec l) {
  Reader r(file, n, path, {"enabled", "beams", "fov_deg", "min_range", "max_range", "height", "rate_hz"});
  l.enabled = r.boolean("enabled", l.enabled);
  l.beams = r.integer("beams", l.beams, 1, 4096);
  l.fov_deg = r.number("fov_deg", l.fov_deg, 1.0, 360.0);
  l.min_range = r.number("min_range", l.min_range, 0.0, 100.0);
  l.max_range = r.number("max_range", l.max_range, 0.1, 100.0);
  if (l.min_range >= l.max_range) r.fail(path + ".min_range", n["min_range"], "must be < max_range " + Reader::num(l.max_range));
  l.height = r.number("height", l.height, 0.01, kGroundRobotHeight);
  l.rate_hz = r.number("rate_hz", l.rate_hz, 0.1, 100.0);
  return l;
}

}  // namespace

// The `faults:` list of the mapping `parent` reads (a world file or a faults file).
static std::vector<Fault> readFaults(const std::string& file, const Reader& parent, const std::vector<RobotSpec>& robots,
                                     const std::string& kind) {
  const YAML::Node list = parent.get("faults");
  if (!list.IsSequence()) parent.fail("faults", list, "must be a list of faults");
  std::vector<Fault> faults;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = "faults[" + std::to_string(i) + "]";
    Reader f(file, list[i], path, {"type", "agent", "start", "duration", "slip"}, kind);
    Fault fault;
    const std::string type = f.text("type", "", true);
    if (type == "camera_blackout") fault.type = Fault::Type::CameraBlackout;
    else if (type == "wheel_slip") fault.type = Fault::Type::WheelSlip;
    else if (type == "unresponsive") fault.type = Fault::Type::Unresponsive;
    else f.fail(path + ".type", list[i]["type"], "is not one of camera_blackout, wheel_slip, unresponsive");
    fault.agent = f.text("agent", "", true);
    bool found = false;
    for (std::size_t k = 0; k < robots.size() && !found; ++k)
      if (robots[k].name == fault.agent) {
        fault.agent_index = k;
        found = true;
      }
    if (!found) {
      std::string names;
      for (const auto& rb : robots) names += (names.empty() ? "" : ", ") + rb.name;
      f.fail(path + ".agent", list[i]["agent"], "is not a robot of the world (" + names + ")");
    }
    fault.start = f.number("start", 0.0, 0.0, 1e9, true);
    fault.duration = f.number("duration", 0.0, 1e-3, 1e9, true);
    if (f.has("slip") && fault.type != Fault::Type::WheelSlip) f.fail(path + ".slip", list[i]["slip"], "is only accepted for type wheel_slip");
    fault.slip = f.number("slip", 0.5, 0.0, 0.95);
    faults.push_back(fault);
  }
  return faults;
}

const char* toString(Fault::Type t) {
  switch (t) {
    case Fault::Type::CameraBlackout: return "camera_blackout";
    case Fault::Type::WheelSlip: return "wheel_slip";
    case Fault::Type::Unresponsive: return "unresponsive";
  }
  return "?";
}

WorldSpec parseWorld(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw WorldError("world " + file + ": line " + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  if (!root || root.IsNull()) throw WorldError("world " + file + ": the file is empty");
  Reader r(file, root, "",
           {"name", "description", "map", "wall_height", "texture", "floor_texture", "resolution", "odometry_noise",
            "camera", "boxes", "robots", "faults"});
  WorldSpec w;
  w.file = file;
  w.name = r.text("name", "", true);
  if (r.has("map")) {
    const std::string m = r.text("map", "");
    w.map_path = m[0] == '/' ? m : dirOf(file) + "/" + m;
  }
  w.wall_height = r.number("wall_height", 2.5, 0.05, 50.0);
  w.texture = r.number("texture", 0.7, 0.0, 1.0);
  w.floor_texture = r.number("floor_texture", 0.15, 0.0, 1.0);
  w.resolution = r.number("resolution", 0.05, 0.01, 1.0);
  if (r.has("odometry_noise")) {
    Reader o(file, r.get("odometry_noise"), "odometry_noise", {"per_m", "per_rad"});
    w.odometry_noise.per_m = o.number("per_m", w.odometry_noise.per_m, 0.0, 1.0);
    w.odometry_noise.per_rad = o.number("per_rad", w.odometry_noise.per_rad, 0.0, 1.0);
  }
  if (r.has("boxes")) {
    const YAML::Node boxes = r.get("boxes");
    if (!boxes.IsSequence()) r.fail("boxes", boxes, "must be a list of boxes");
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const std::string path = "boxes[" + std::to_string(i) + "]";
      Reader b(file, boxes[i], path, {"name", "center", "size", "yaw", "texture"});
      Box box;
      box.name = b.text("name", path);
      const auto c = b.vec("center", 3, true);
      const auto s = b.vec("size", 3, true);
      for (int k = 0; k < 3; ++k) {
        box.center[k] = c[static_cast<std::size_t>(k)];
        box.size[k] = s[static_cast<std::size_t>(k)];
        if (!(box.size[k] > 0.0)) b.fail(path + ".size", boxes[i]["size"], "must have three sizes > 0");
      }
      if (box.zmin() < -1e-9) b.fail(path + ".center", boxes[i]["center"], "puts the box below the floor (z - size_z / 2 < 0)");
      box.yaw = b.number("yaw", 0.0, -2 * M_PI, 2 * M_PI);
      box.texture = b.number("texture", w.texture, 0.0, 1.0);
      w.boxes.push_back(box);
    }
  }
  CameraSpec default_camera;
  if (r.has("camera")) default_camera = readCamera(file, r.get("camera"), "camera", default_camera);
  const YAML::Node robots = r.get("robots");
  if (!robots) throw WorldError("world " + file + ": missing key 'robots' (a list of at least one robot)");
  if (!robots.IsSequence() || robots.size() == 0) r.fail("robots", robots, "must be a list of at least one robot");
  std::set<std::string> names;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const std::string path = "robots[" + std::to_string(i) + "]";
    Reader rb(file, robots[i], path, {"name", "type", "pose", "altitude", "camera", "laser"});
    RobotSpec rs;
    rs.camera = default_camera;
    rs.name = rb.text("name", "", true);
    if (!names.insert(rs.name).second) rb.fail(path + ".name", robots[i]["name"], "is used by another robot");
    const std::string type = rb.text("type", "ground");
    if (type == "ground") rs.type = AgentType::Ground;
    else if (type == "uav") rs.type = AgentType::Uav;
    else rb.fail(path + ".type", robots[i]["type"], "is not one of ground, uav");
    const auto p = rb.vec("pose", 3, true);
    rs.pose = {p[0], p[1], p[2]};
    if (rs.type == AgentType::Uav) {
      const YAML::Node a = robots[i]["altitude"];
      if (a) {
        double alt = 0;
        try {
          alt = a.as<double>();
        } catch (const YAML::Exception&) {
          rb.fail(path + ".altitude", a, "is not a number");
        }
        if (!(alt > 0.0)) rb.fail(path + ".altitude", a, "must be > 0 (above the floor)");
      }
      rs.altitude = rb.number("altitude", 5.0, 0.0, 100.0);
      rs.camera.pitch_deg = -90.0;
      rs.laser.enabled = false;
    } else if (rb.has("altitude")) {
      rb.fail(path + ".altitude", robots[i]["altitude"], "is only accepted for type uav");
    }
    if (rb.has("camera")) rs.camera = readCamera(file, robots[i]["camera"], path + ".camera", rs.camera);
    if (rb.has("laser")) rs.laser = readLaser(file, robots[i]["laser"], path + ".laser", rs.laser);
    w.robots.push_back(rs);
  }
  if (r.has("faults")) w.faults = readFaults(file, r, w.robots, "world");
  return w;
}

std::vector<Fault> loadFaults(const std::string& path, const std::vector<RobotSpec>& robots) {
  std::ifstream in(path);
  if (!in) throw WorldError("faults " + path + ": cannot open file (missing or unreadable)");
  std::stringstream ss;
  ss << in.rdbuf();
  YAML::Node root;
  try {
    root = YAML::Load(ss.str());
  } catch (const YAML::ParserException& e) {
    throw WorldError("faults " + path + ": line " + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  if (!root || root.IsNull()) throw WorldError("faults " + path + ": the file is empty");
  Reader r(path, root, "", {"faults"}, "faults");
  if (!r.has("faults")) throw WorldError("faults " + path + ": missing key 'faults' (a list of faults)");
  return readFaults(path, r, robots, "faults");
}

WorldSpec loadWorld(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw WorldError("world " + path + ": cannot open file (missing or unreadable)");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseWorld(ss.str(), path);
}

}  // namespace sim
}  // namespace acslam
