#include "copycat/common/paths.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "copycat/common/check.h"

#ifndef COPYCAT_SOURCE_DIR
#define COPYCAT_SOURCE_DIR ""
#endif
#ifndef COPYCAT_INSTALL_SHARE_DIR
#define COPYCAT_INSTALL_SHARE_DIR ""
#endif

namespace copycat {

void WriteFileAtomic(const std::string& path, const std::string& bytes, const std::string& what) {
  // A name of this writer's own: processes and threads that share a directory (experiment
  // shards rebuilding results.csv, say) never write into each other's temporary file.
  static std::atomic<uint64_t> counter{0};
  const std::string tmp = path + "." + std::to_string(::getpid()) + "." + std::to_string(counter++) + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  COPYCAT_CHECK_ARG(fd >= 0, what, " '", path, "': cannot create '", tmp, "' (", std::strerror(errno), ")");
  // On any failure the temporary file goes and `path` is left as it was.
  const auto fail = [&](const char* step) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    throw InvalidArgument(StrCat(what, " '", path, "': ", step, " failed (", std::strerror(err), "); '", path,
                                 "' is unchanged and the temporary file was removed"));
  };
  for (size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      fail("write");
    }
    done += static_cast<size_t>(n);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw InvalidArgument(StrCat(what, " '", path, "': write failed at close (", std::strerror(err), "); '",
                                 path, "' is unchanged and the temporary file was removed"));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw InvalidArgument(StrCat(what, " '", path, "': cannot move '", tmp, "' into place (",
                                 std::strerror(err), "); the temporary file was removed"));
  }
}

void CheckWritableFile(const std::string& path, const std::string& what) {
  struct stat st {};
  COPYCAT_CHECK_ARG(!(::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)), what, " '", path,
                    "' is a directory; expected a file name");
  const std::string probe = path + ".write-check";
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  COPYCAT_CHECK_ARG(fd >= 0, what, " '", path, "' cannot be written (", std::strerror(errno), ")");
  ::close(fd);
  ::unlink(probe.c_str());
}

std::string ExecutablePath() {
  char buffer[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  COPYCAT_CHECK_ARG(n > 0, "cannot find this program's own executable (/proc/self/exe)");
  return std::string(buffer, static_cast<size_t>(n));
}

bool FileExists(const std::string& path) {
  struct stat st {};
  return !path.empty() && ::stat(path.c_str(), &st) == 0;
}

void MakeDirs(const std::string& dir) {
  std::string cur;
  for (size_t i = 0; i <= dir.size(); ++i) {
    if (i == dir.size() || dir[i] == '/') {
      if (!cur.empty()) ::mkdir(cur.c_str(), 0755);
    }
    if (i < dir.size()) cur += dir[i];
  }
}

void MakeParentDirs(const std::string& path) {
  const auto slash = path.rfind('/');
  if (slash != std::string::npos && slash > 0) MakeDirs(path.substr(0, slash));
}

std::string DataRoot() {
  if (const char* env = std::getenv("COPYCAT_DATA_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  const std::string source = COPYCAT_SOURCE_DIR;
  if (FileExists(source + "/models")) return source;
  return COPYCAT_INSTALL_SHARE_DIR;
}

std::string FindDataFile(const std::string& relative) {
  const std::string path = DataRoot() + "/" + relative;
  COPYCAT_CHECK_ARG(FileExists(path), "data file '", relative, "' not found at '", path,
                    "'; expected it under the package root (set COPYCAT_DATA_DIR to override)");
  return path;
}

}  // namespace copycat
