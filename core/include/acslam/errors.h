// Typed errors of acslam. Every error carries the context a user needs to fix the input
// (file, id, key, value); what() is a single line meant to be printed as is.
#pragma once

#include <stdexcept>
#include <string>

namespace acslam {

// Base of all acslam errors: a one-line, user-facing message.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

// A configuration file (plugin YAML) is malformed or names something that does not exist.
class ConfigError : public Error {
 public:
  ConfigError(const std::string& file, const std::string& message)
      : Error(file.empty() ? message : file + ": " + message), file_(file) {}
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// A map (map_server YAML + image) is missing, corrupt or out of range.
class MapError : public Error {
 public:
  explicit MapError(const std::string& what) : Error(what) {}
};

// A plugin was used before initialize(), or was given input it cannot handle.
class PluginError : public Error {
 public:
  explicit PluginError(const std::string& what) : Error(what) {}
};

}  // namespace acslam
