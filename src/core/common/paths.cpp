#include "copycat/common/paths.h"

#include <sys/stat.h>

#include <cstdlib>

#include "copycat/common/check.h"

#ifndef COPYCAT_SOURCE_DIR
#define COPYCAT_SOURCE_DIR ""
#endif
#ifndef COPYCAT_INSTALL_SHARE_DIR
#define COPYCAT_INSTALL_SHARE_DIR ""
#endif

namespace copycat {

bool FileExists(const std::string& path) {
  struct stat st {};
  return !path.empty() && ::stat(path.c_str(), &st) == 0;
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
