#include "acslam/fs_utils.h"

#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "acslam/errors.h"

namespace acslam {

std::string dirOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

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

void writeFileAtomic(const std::string& path, const std::string& content) {
  // host and pid: writers on two machines sharing the folder never share a temporary file
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  const std::string tmp = path + ".tmp." + host + "." + std::to_string(getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw Error("cannot write '" + path + "': " + std::strerror(errno));
  const bool written = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const int write_errno = errno;
  const bool flushed = std::fflush(f) == 0 && fsync(fileno(f)) == 0;
  const int flush_errno = errno;
  std::fclose(f);
  if (!written || !flushed) {
    std::remove(tmp.c_str());
    throw Error("cannot write '" + path + "': " + std::strerror(written ? flush_errno : write_errno));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    throw Error("cannot write '" + path + "': rename failed: " + std::strerror(e));
  }
}

void requireFreeSpace(const std::string& dir, unsigned long long bytes, const std::string& what) {
  struct statvfs st;
  if (statvfs(dir.c_str(), &st) != 0) throw Error(what + ": cannot inspect '" + dir + "': " + std::strerror(errno));
  const unsigned long long avail = static_cast<unsigned long long>(st.f_bavail) * st.f_frsize;
  if (avail < bytes) {
    std::ostringstream o;
    o << what << ": only " << avail / 1024 << " KiB free on the file system of '" << dir << "', "
      << bytes / 1024 << " KiB needed";
    throw Error(o.str());
  }
}

}  // namespace acslam
