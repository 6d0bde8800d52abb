#include "acslam/plugin_catalog.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>

#include <tinyxml2.h>

#include "acslam/errors.h"

namespace acslam {
namespace {

std::string attr(const tinyxml2::XMLElement* e, const char* name) {
  const char* v = e->Attribute(name);
  return v ? std::string(v) : std::string();
}

bool parseNumber(const std::string& s, double* out) {
  if (s.empty()) return false;
  if (s == "inf") { *out = INFINITY; return true; }
  if (s == "-inf") { *out = -INFINITY; return true; }
  char* end = nullptr;
  *out = std::strtod(s.c_str(), &end);
  return end && *end == '\0';
}

bool parseInt(const std::string& s, int64_t* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  *out = std::strtoll(s.c_str(), &end, 10);
  return end && *end == '\0';
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) { out.push_back(cur); cur.clear(); }
    else if (c != ' ') cur += c;
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

ParamSpec parseParam(const tinyxml2::XMLElement* e, const std::string& file, const std::string& cls) {
  auto bad = [&](const std::string& msg) -> ConfigError {
    return ConfigError(file, "line " + std::to_string(e->GetLineNum()) + ": class '" + cls + "': " + msg);
  };
  ParamSpec p;
  p.name = attr(e, "name");
  if (p.name.empty()) throw bad("<param> without a name");
  try {
    p.type = paramTypeFromString(attr(e, "type"));
  } catch (const std::invalid_argument& ex) {
    throw bad("parameter '" + p.name + "': " + ex.what());
  }
  p.description = attr(e, "description");
  const std::string def = attr(e, "default");
  if (!e->Attribute("default")) throw bad("parameter '" + p.name + "' has no default");
  for (const char* bound : {"min", "max"}) {
    if (!e->Attribute(bound)) continue;
    double v = 0;
    if (!parseNumber(attr(e, bound), &v)) throw bad("parameter '" + p.name + "': " + bound + "='" + attr(e, bound) + "' is not a number");
    (std::string(bound) == "min" ? p.min : p.max) = v;
  }
  if (e->Attribute("choices")) p.choices = split(attr(e, "choices"), ',');
  switch (p.type) {
    case ParamType::Bool:
      if (def != "true" && def != "false") throw bad("parameter '" + p.name + "': default '" + def + "' is not true/false");
      p.default_value = def == "true";
      break;
    case ParamType::Int: {
      int64_t v = 0;
      if (!parseInt(def, &v)) throw bad("parameter '" + p.name + "': default '" + def + "' is not an int");
      p.default_value = v;
      break;
    }
    case ParamType::Double: {
      double v = 0;
      if (!parseNumber(def, &v)) throw bad("parameter '" + p.name + "': default '" + def + "' is not a number");
      p.default_value = v;
      break;
    }
    case ParamType::String:
      p.default_value = def;
      break;
  }
  const std::string why = p.check(p.default_value);
  if (!why.empty()) throw bad("parameter '" + p.name + "': default " + formatValue(p.default_value) + " " + why);
  return p;
}

}  // namespace

const ParamSpec* PluginDescription::findParam(const std::string& name) const {
  for (const auto& p : params)
    if (p.name == name) return &p;
  return nullptr;
}

std::vector<std::string> PluginDescription::paramNames() const {
  std::vector<std::string> out;
  for (const auto& p : params) out.push_back(p.name);
  return out;
}

ParamSet PluginDescription::defaults() const {
  ParamSet s;
  for (const auto& p : params) s.set(p.name, p.default_value);
  return s;
}

void PluginCatalog::addXmlFile(const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
    throw ConfigError(path, std::string("cannot read plugin description: ") +
                                (doc.ErrorStr() ? doc.ErrorStr() : "unknown XML error"));
  }
  const tinyxml2::XMLElement* root = doc.RootElement();
  std::vector<const tinyxml2::XMLElement*> libraries;
  if (root && std::string(root->Name()) == "library") {
    libraries.push_back(root);
  } else if (root && std::string(root->Name()) == "class_libraries") {
    for (auto* l = root->FirstChildElement("library"); l; l = l->NextSiblingElement("library")) libraries.push_back(l);
  } else {
    throw ConfigError(path, "root element must be <library> or <class_libraries>");
  }
  for (const auto* lib : libraries) {
    for (auto* c = lib->FirstChildElement("class"); c; c = c->NextSiblingElement("class")) {
      PluginDescription d;
      d.type = attr(c, "type");
      d.base_class = attr(c, "base_class_type");
      d.library = attr(lib, "path");
      d.manifest = path;
      if (d.type.empty() || d.base_class.empty())
        throw ConfigError(path, "line " + std::to_string(c->GetLineNum()) + ": <class> needs type and base_class_type");
      if (const auto* desc = c->FirstChildElement("description"); desc && desc->GetText()) {
        std::string text = desc->GetText();
        std::string norm;
        bool space = false;
        for (char ch : text) {
          if (ch == '\n' || ch == '\t' || ch == ' ') { space = !norm.empty(); continue; }
          if (space) norm += ' ';
          space = false;
          norm += ch;
        }
        d.description = norm;
      }
      std::set<std::string> seen;
      for (auto* p = c->FirstChildElement("param"); p; p = p->NextSiblingElement("param")) {
        ParamSpec spec = parseParam(p, path, d.type);
        if (!seen.insert(spec.name).second)
          throw ConfigError(path, "class '" + d.type + "': parameter '" + spec.name + "' declared twice");
        if (spec.name == "plugin")
          throw ConfigError(path, "class '" + d.type + "': 'plugin' is reserved and cannot be a parameter name");
        d.params.push_back(std::move(spec));
      }
      plugins_[d.base_class + "/" + d.type] = std::move(d);
    }
  }
}

PluginCatalog PluginCatalog::fromXmlFiles(const std::vector<std::string>& paths) {
  PluginCatalog c;
  for (const auto& p : paths) c.addXmlFile(p);
  return c;
}

const PluginDescription* PluginCatalog::find(const std::string& base_class, const std::string& type) const {
  const auto it = plugins_.find(base_class + "/" + type);
  return it == plugins_.end() ? nullptr : &it->second;
}

std::vector<const PluginDescription*> PluginCatalog::forBase(const std::string& base_class) const {
  std::vector<const PluginDescription*> out;
  for (const auto& [key, d] : plugins_)
    if (d.base_class == base_class) out.push_back(&d);
  return out;
}

std::vector<std::string> PluginCatalog::typeNames(const std::string& base_class) const {
  std::vector<std::string> out;
  for (const auto* d : forBase(base_class)) out.push_back(d->type);
  return out;
}

std::vector<std::string> PluginCatalog::baseClasses() const {
  std::set<std::string> s;
  for (const auto& [key, d] : plugins_) s.insert(d.base_class);
  return {s.begin(), s.end()};
}

}  // namespace acslam
