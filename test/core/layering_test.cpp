// The core stays ROS-free: no file under include/copycat or src/core includes a ROS header.
// (On Debian, ROS headers live in /usr/include, so include paths alone cannot enforce it.)
#include <dirent.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <map>
#include <set>
#include <regex>
#include <string>
#include <vector>

namespace {

void ListFiles(const std::string& dir, std::vector<std::string>* out) {
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) return;
  while (dirent* e = readdir(d)) {
    const std::string name = e->d_name;
    if (name == "." || name == "..") continue;
    const std::string path = dir + "/" + name;
    struct stat st {};
    stat(path.c_str(), &st);
    if (S_ISDIR(st.st_mode)) {
      ListFiles(path, out);
    } else {
      out->push_back(path);
    }
  }
  closedir(d);
}

TEST(Layering, CoreIncludesNoRosHeader) {
  const std::regex ros_include(
      R"(#\s*include\s*[<"](ros|rosbag|tf2_ros|tf2|urdf|[a-z_]*_msgs|copycat_ros|copycat_imitation)/)");
  std::vector<std::string> files;
  ListFiles(std::string(COPYCAT_SOURCE_DIR) + "/include/copycat", &files);
  ListFiles(std::string(COPYCAT_SOURCE_DIR) + "/src/core", &files);
  ASSERT_GT(files.size(), 10u);
  for (const auto& path : files) {
    std::ifstream in(path);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      EXPECT_FALSE(std::regex_search(line, ros_include)) << path << ":" << n << ": " << line;
    }
  }
}

// The core's modules depend downwards only: a file of module M includes copycat/<N>/... only
// for the modules N below M (il/ and eval/ once included each other: CCIL's rollouts went
// through eval/, keyframe's regressor was eval's; both now live below il/).
TEST(Layering, CoreModulesDependDownwardsOnly) {
  const std::map<std::string, std::set<std::string>> below = {
      {"common", {}},
      {"sim", {"common"}},
      {"nn", {"common"}},
      {"control", {"common", "sim"}},
      {"data", {"common", "sim", "nn", "control"}},
      {"rl", {"common", "sim", "nn", "data", "control"}},
      {"il", {"common", "sim", "nn", "data", "rl", "control"}},
      {"eval", {"common", "sim", "nn", "data", "rl", "il", "control"}},
      {"experiment", {"common", "sim", "nn", "data", "rl", "il", "eval", "control"}},
      {"render", {"common", "sim", "nn", "data", "rl", "il", "eval", "control"}},
      {"hdf5", {"common", "sim", "data", "control"}},
  };
  const std::regex module_of(R"((include/copycat|src/core)/([a-z_]+)/)");
  const std::regex include(R"(#\s*include\s*"copycat/([a-z_]+)/)");
  std::vector<std::string> files;
  ListFiles(std::string(COPYCAT_SOURCE_DIR) + "/include/copycat", &files);
  ListFiles(std::string(COPYCAT_SOURCE_DIR) + "/src/core", &files);
  int checked = 0;
  for (const auto& path : files) {
    std::smatch m;
    if (!std::regex_search(path, m, module_of)) continue;
    const std::string module = m[2];
    ASSERT_TRUE(below.count(module)) << "a core module the test does not know: " << module << " (" << path << ")";
    std::ifstream in(path);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      std::smatch inc;
      if (!std::regex_search(line, inc, include)) continue;
      const std::string dep = inc[1];
      ++checked;
      EXPECT_TRUE(dep == module || below.at(module).count(dep))
          << path << ":" << n << ": module " << module << " includes " << dep << ", which is not below it";
    }
  }
  EXPECT_GT(checked, 100);
}

}  // namespace
