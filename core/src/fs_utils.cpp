#include "acslam/fs_utils.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>

#include "acslam/errors.h"

namespace acslam {

void makeDirectories(const std::string& dir, const std::string& what) {
  std::string cur;
  std::stringstream ss(dir);
  std::string part;
  if (!dir.empty() && dir[0] == '/') cur = "/";
  while (std::getline(ss, part, '/')) {
    if (part.empty()) continue;
    cur += part + "/";
    if (mkdir(cur.c_str(), 0755) != 0 && errno != EEXIST)
      throw Error(what + ": cannot create directory '" + cur + "': " + std::strerror(errno));
  }
  if (access(dir.c_str(), W_OK) != 0) throw Error(what + ": directory '" + dir + "' is not writable");
}

}  // namespace acslam
