#include "acslam/parameters.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "acslam/errors.h"

namespace acslam {

const char* toString(ParamType t) {
  switch (t) {
    case ParamType::Bool: return "bool";
    case ParamType::Int: return "int";
    case ParamType::Double: return "double";
    case ParamType::String: return "string";
  }
  return "?";
}

ParamType paramTypeFromString(const std::string& s) {
  if (s == "bool") return ParamType::Bool;
  if (s == "int") return ParamType::Int;
  if (s == "double") return ParamType::Double;
  if (s == "string") return ParamType::String;
  throw std::invalid_argument("unknown parameter type '" + s + "' (expected bool, int, double or string)");
}

namespace {
std::string num(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (v == std::floor(v) && std::fabs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  std::ostringstream os;
  os << v;
  return os.str();
}
}  // namespace

std::string formatValue(const ParamValue& v) {
  struct V {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return num(d); }
    std::string operator()(const std::string& s) const { return "'" + s + "'"; }
  };
  return std::visit(V{}, v);
}

std::string ParamSpec::rangeText() const {
  if (type == ParamType::String) {
    if (choices.empty()) return "any";
    std::string s = "one of {";
    for (std::size_t i = 0; i < choices.size(); ++i) s += (i ? ", " : "") + choices[i];
    return s + "}";
  }
  if (type == ParamType::Bool) return "true or false";
  if (!min && !max) return "any";
  return (min ? "[" + num(*min) : "(-inf") + ", " + (max ? num(*max) + "]" : "inf)");
}

std::string ParamSpec::check(const ParamValue& v) const {
  double x = 0.0;
  switch (type) {
    case ParamType::Bool:
      return std::holds_alternative<bool>(v) ? "" : "expected a bool";
    case ParamType::String: {
      if (!std::holds_alternative<std::string>(v)) return "expected a string";
      if (choices.empty()) return "";
      for (const auto& c : choices)
        if (c == std::get<std::string>(v)) return "";
      return "is not " + rangeText();
    }
    case ParamType::Int:
      if (!std::holds_alternative<int64_t>(v)) return "expected an int";
      x = static_cast<double>(std::get<int64_t>(v));
      break;
    case ParamType::Double:
      if (std::holds_alternative<int64_t>(v)) x = static_cast<double>(std::get<int64_t>(v));
      else if (std::holds_alternative<double>(v)) x = std::get<double>(v);
      else return "expected a double";
      if (!std::isfinite(x)) return "is not a finite number";
      break;
  }
  if ((min && x < *min) || (max && x > *max)) return "is out of range " + rangeText();
  return "";
}

const ParamValue& ParamSet::get(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) throw PluginError("parameter '" + name + "' is not set (is it declared in the plugin description?)");
  return it->second;
}

bool ParamSet::getBool(const std::string& name) const {
  const ParamValue& v = get(name);
  if (!std::holds_alternative<bool>(v)) throw PluginError("parameter '" + name + "' is not a bool");
  return std::get<bool>(v);
}

int64_t ParamSet::getInt(const std::string& name) const {
  const ParamValue& v = get(name);
  if (!std::holds_alternative<int64_t>(v)) throw PluginError("parameter '" + name + "' is not an int");
  return std::get<int64_t>(v);
}

double ParamSet::getDouble(const std::string& name) const {
  const ParamValue& v = get(name);
  if (std::holds_alternative<int64_t>(v)) return static_cast<double>(std::get<int64_t>(v));
  if (!std::holds_alternative<double>(v)) throw PluginError("parameter '" + name + "' is not a double");
  return std::get<double>(v);
}

const std::string& ParamSet::getString(const std::string& name) const {
  const ParamValue& v = get(name);
  if (!std::holds_alternative<std::string>(v)) throw PluginError("parameter '" + name + "' is not a string");
  return std::get<std::string>(v);
}

}  // namespace acslam
