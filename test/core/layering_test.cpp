// The core stays ROS-free: no file under include/copycat or src/core includes a ROS header.
// (On Debian, ROS headers live in /usr/include, so include paths alone cannot enforce it.)
#include <dirent.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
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

}  // namespace
