#include "copycat/common/paths.h"

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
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
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    COPYCAT_CHECK_ARG(out.good(), what, " '", path, "': cannot open for writing");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    COPYCAT_CHECK_ARG(out.good(), what, " '", path, "': write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InvalidArgument(StrCat(what, " '", path, "': cannot move the temporary file into place"));
  }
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
