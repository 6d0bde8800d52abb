// PluginCatalog: what plugins exist, read from pluginlib plugin-description XML files
// (the same files pluginlib loads), including each class's declared parameters:
//
//   <class name="acslam::MinSizeFilter" type="acslam::MinSizeFilter"
//          base_class_type="acslam::FrontierFilter">
//     <description>...</description>
//     <param name="min_size" type="int" default="5" min="1" max="100000" description="..."/>
//   </class>
//
// Reading the catalog loads no library, so a configuration can be validated before anything
// is loaded.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "acslam/parameters.h"

namespace acslam {

struct PluginDescription {
  std::string type;        // e.g. "acslam::MinSizeFilter"
  std::string base_class;  // e.g. "acslam::FrontierFilter"
  std::string description;
  std::string library;     // e.g. "lib/libacslam_frontier_filters"
  std::string manifest;    // the XML file it was declared in
  std::vector<ParamSpec> params;

  const ParamSpec* findParam(const std::string& name) const;
  std::vector<std::string> paramNames() const;
  ParamSet defaults() const;
};

class PluginCatalog {
 public:
  // Parses one plugin-description XML; throws acslam::ConfigError naming the file, the class
  // and the attribute for malformed XML or parameter declarations.
  void addXmlFile(const std::string& path);
  static PluginCatalog fromXmlFiles(const std::vector<std::string>& paths);

  const PluginDescription* find(const std::string& base_class, const std::string& type) const;
  // Declared types of one interface, sorted by name.
  std::vector<const PluginDescription*> forBase(const std::string& base_class) const;
  std::vector<std::string> typeNames(const std::string& base_class) const;
  std::vector<std::string> baseClasses() const;
  std::size_t size() const { return plugins_.size(); }

 private:
  std::map<std::string, PluginDescription> plugins_;  // keyed by base_class + "/" + type
};

}  // namespace acslam
