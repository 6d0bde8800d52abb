#include "acslam/config.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "acslam/errors.h"

namespace acslam {
namespace {

std::string join(const std::vector<std::string>& v, const std::string& sep = ", ") {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

int lineOf(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

std::string where(const std::string& file, int line) {
  return line > 0 ? file + ":" + std::to_string(line) : file;
}

[[noreturn]] void fail(const std::string& file, int line, const std::string& msg) {
  throw ConfigError(where(file, line), msg);
}

std::string describe(const YAML::Node& n) {
  if (n.IsNull()) return "(empty)";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "(undefined)";
}

// Converts a YAML value to the declared type; returns an error text or "".
std::string convert(const YAML::Node& n, const ParamSpec& spec, ParamValue* out) {
  if (!n.IsScalar()) return "expected a " + std::string(toString(spec.type)) + ", got " + describe(n);
  const std::string& s = n.Scalar();
  switch (spec.type) {
    case ParamType::Bool:
      if (s == "true" || s == "True" || s == "TRUE") { *out = true; return ""; }
      if (s == "false" || s == "False" || s == "FALSE") { *out = false; return ""; }
      return "expected a bool (true or false)";
    case ParamType::Int: {
      char* end = nullptr;
      errno = 0;
      const long long v = std::strtoll(s.c_str(), &end, 10);
      if (s.empty() || *end != '\0' || errno == ERANGE) return "expected an int";
      *out = static_cast<int64_t>(v);
      return "";
    }
    case ParamType::Double: {
      char* end = nullptr;
      const double v = std::strtod(s.c_str(), &end);
      if (s.empty() || *end != '\0') return "expected a double";
      if (!std::isfinite(v)) return "is not a finite number";
      *out = v;
      return "";
    }
    case ParamType::String:
      *out = s;
      return "";
  }
  return "unsupported type";
}

}  // namespace

const std::vector<SlotSpec>& standardSlots() {
  static const std::vector<SlotSpec> slots = {
      {"frontier_detectors", "acslam::FrontierDetector", -1, "frontier detectors; their outputs are united"},
      {"frontier_filters", "acslam::FrontierFilter", -1, "ordered filter chain applied to the detected frontiers"},
      {"server_filters", "acslam::FrontierFilter", -1,
       "filter chain the central server applies to the union of every robot's filtered frontiers"},
      {"utility_functions", "acslam::UtilityFunction", -1, "utilities scoring each candidate; summed"},
      {"goal_allocators", "acslam::GoalAllocator", 1, "chooses goals for the team"},
      {"relocalization_policies", "acslam::RelocalizationPolicy", 1, "decides when and where to re-localize"},
      {"path_planners", "acslam::PathPlanner", 1, "plans paths to candidates and goals"},
  };
  return slots;
}

const SlotSpec* findSlot(const std::string& key) {
  for (const auto& s : standardSlots())
    if (s.key == key) return &s;
  return nullptr;
}

const std::vector<PluginConfig>& PipelineConfig::slot(const std::string& key) const {
  static const std::vector<PluginConfig> empty;
  const auto it = slots.find(key);
  return it == slots.end() ? empty : it->second;
}

std::size_t PipelineConfig::pluginCount() const {
  std::size_t n = 0;
  for (const auto& [k, v] : slots) n += v.size();
  return n;
}

PipelineConfig parseConfig(const std::string& text, const std::string& file,
                           const PluginCatalog& catalog, const ConfigOptions& options) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    fail(file, e.mark.line + 1, "YAML syntax error: " + e.msg);
  }
  if (root.IsNull()) fail(file, 0, "the configuration is empty");
  if (!root.IsMap()) fail(file, lineOf(root), "the configuration must be a YAML mapping of slots and ids");

  // Top-level keys, with duplicate detection (yaml-cpp keeps duplicates when iterating).
  std::map<std::string, YAML::Node> top;
  std::map<std::string, int> top_line;
  for (const auto& kv : root) {
    const int line = lineOf(kv.first);
    if (!kv.first.IsScalar()) fail(file, line, "a top-level key is " + describe(kv.first) + ", not a name (a slot or an id)");
    const std::string key = kv.first.Scalar();
    if (top.count(key))
      fail(file, line, "duplicate id '" + key + "' (first defined at line " + std::to_string(top_line[key]) + ")");
    top[key] = kv.second;
    top_line[key] = line;
  }

  std::vector<std::string> slot_keys;
  for (const auto& s : standardSlots()) slot_keys.push_back(s.key);

  PipelineConfig cfg;
  cfg.file = file;
  std::map<std::string, std::string> id_slot;  // id -> slot that lists it

  for (const auto& slot : standardSlots()) {
    const auto it = top.find(slot.key);
    if (it == top.end()) {
      if (options.required_slots.count(slot.key))
        fail(file, 0, "slot '" + slot.key + "' is missing; it must list at least one id of a " +
                          slot.base_class + " plugin");
      continue;
    }
    const YAML::Node& list = it->second;
    const int line = top_line[slot.key];
    if (!list.IsSequence())
      fail(file, line, "slot '" + slot.key + "' must be a list of ids, e.g. " + slot.key + ": [my_id], got " +
                           describe(list));
    if (list.size() == 0 && options.required_slots.count(slot.key))
      fail(file, line, "slot '" + slot.key + "' is empty; it must list at least one id");
    if (slot.max_count >= 0 && static_cast<int>(list.size()) > slot.max_count)
      fail(file, line, "slot '" + slot.key + "' lists " + std::to_string(list.size()) + " ids; at most " +
                           std::to_string(slot.max_count) + " allowed");
    auto& out = cfg.slots[slot.key];
    for (const auto& item : list) {
      if (!item.IsScalar() || item.Scalar().empty())
        fail(file, lineOf(item), "slot '" + slot.key + "': each entry must be an id, got " + describe(item));
      const std::string id = item.Scalar();
      if (id_slot.count(id))
        fail(file, lineOf(item), "duplicate id '" + id + "': listed in '" + id_slot[id] + "' and again in '" +
                                     slot.key + "'; give each instance its own id");
      if (findSlot(id) || options.extra_sections.count(id))
        fail(file, lineOf(item), "id '" + id + "' in slot '" + slot.key + "' is a reserved key");
      id_slot[id] = slot.key;

      const auto blk = top.find(id);
      if (blk == top.end())
        fail(file, lineOf(item), "id '" + id + "' is listed in '" + slot.key +
                                     "' but has no block; add '" + id + ":' with a 'plugin:' key");
      const YAML::Node& block = blk->second;
      const int bline = top_line[id];
      if (!block.IsMap())
        fail(file, bline, "id '" + id + "': block must be a mapping with a 'plugin:' key, got " + describe(block));

      PluginConfig pc;
      pc.id = id;
      pc.slot = slot.key;
      pc.line = bline;
      // keys of the block, with duplicates detected
      std::map<std::string, YAML::Node> keys;
      std::vector<std::pair<std::string, int>> order;
      for (const auto& kv : block) {
        if (!kv.first.IsScalar())
          fail(file, lineOf(kv.first), "id '" + id + "': a key is " + describe(kv.first) + ", not a parameter name");
        const std::string k = kv.first.Scalar();
        if (keys.count(k)) fail(file, lineOf(kv.first), "id '" + id + "': duplicate key '" + k + "'");
        keys[k] = kv.second;
        order.emplace_back(k, lineOf(kv.first));
      }
      const auto pk = keys.find("plugin");
      if (pk == keys.end())
        fail(file, bline, "id '" + id + "': missing 'plugin:' key (the " + slot.base_class +
                              " type, one of: " + join(catalog.typeNames(slot.base_class)) + ")");
      if (!pk->second.IsScalar() || pk->second.Scalar().empty())
        fail(file, lineOf(pk->second), "id '" + id + "': key 'plugin' must be a type name, got " + describe(pk->second));
      pc.type = pk->second.Scalar();
      const PluginDescription* desc = catalog.find(slot.base_class, pc.type);
      if (!desc) {
        const auto names = catalog.typeNames(slot.base_class);
        fail(file, lineOf(pk->second),
             "id '" + id + "': unknown plugin type '" + pc.type + "' for slot '" + slot.key + "'; declared " +
                 slot.base_class + " types: " + (names.empty() ? std::string("(none)") : join(names)));
      }
      pc.params = desc->defaults();
      for (const auto& [k, kline] : order) {
        if (k == "plugin") continue;
        const ParamSpec* spec = desc->findParam(k);
        if (!spec) {
          const auto accepted = desc->paramNames();
          fail(file, kline, "id '" + id + "' (" + pc.type + "): unknown parameter '" + k + "' = " +
                                describe(keys[k]) + "; accepted keys: plugin" +
                                (accepted.empty() ? std::string() : ", " + join(accepted)));
        }
        ParamValue v;
        std::string why = convert(keys[k], *spec, &v);
        if (why.empty()) why = spec->check(v);
        if (!why.empty())
          fail(file, kline, "id '" + id + "' (" + pc.type + "): parameter '" + k + "' = " + describe(keys[k]) + " " +
                                why + " (" + toString(spec->type) + ", range " + spec->rangeText() + ")");
        pc.params.set(k, v);
      }
      out.push_back(std::move(pc));
    }
  }

  for (const auto& [key, node] : top) {
    if (findSlot(key) || id_slot.count(key) || options.extra_sections.count(key)) continue;
    std::vector<std::string> extra(options.extra_sections.begin(), options.extra_sections.end());
    fail(file, top_line[key], "key '" + key + "' is neither a slot nor an id listed in a slot; slots: " +
                                  join(slot_keys) + (extra.empty() ? "" : "; other sections: " + join(extra)));
  }
  return cfg;
}

PipelineConfig loadConfig(const std::string& path, const PluginCatalog& catalog, const ConfigOptions& options) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "cannot open configuration file (missing or unreadable)");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseConfig(ss.str(), path, catalog, options);
}

}  // namespace acslam
