// Plugin parameters declared as data. A plugin's declaration (in its plugin_descriptions XML)
// lists name, type, default, range and description; the same declaration validates the YAML,
// supplies defaults and is printed by `acslam plugins`. A plugin reads its resolved values
// from a ParamSet, which always holds every declared parameter.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace acslam {

enum class ParamType { Bool, Int, Double, String };

const char* toString(ParamType t);
// Throws std::invalid_argument for an unknown type name.
ParamType paramTypeFromString(const std::string& s);

using ParamValue = std::variant<bool, int64_t, double, std::string>;

std::string formatValue(const ParamValue& v);

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Double;
  ParamValue default_value;
  std::optional<double> min;            // numeric types, inclusive
  std::optional<double> max;            // numeric types, inclusive
  std::vector<std::string> choices;     // strings: allowed values (empty = any)
  std::string description;

  // "[0, 255]", "[0, inf)", "one of {a, b}", or "any".
  std::string rangeText() const;
  // Empty when `v` is allowed, else the reason ("out of range [0, 255]").
  std::string check(const ParamValue& v) const;
};

class ParamSet {
 public:
  void set(const std::string& name, ParamValue v) { values_[name] = std::move(v); }
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  const std::map<std::string, ParamValue>& values() const { return values_; }

  // Typed getters; throw acslam::PluginError naming the key when missing or of another type.
  bool getBool(const std::string& name) const;
  int64_t getInt(const std::string& name) const;
  double getDouble(const std::string& name) const;  // an Int value is promoted
  const std::string& getString(const std::string& name) const;

 private:
  const ParamValue& get(const std::string& name) const;
  std::map<std::string, ParamValue> values_;
};

}  // namespace acslam
