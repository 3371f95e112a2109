// package.xml, config/dependencies.tsv and scripts/setup.sh agree: every declared rosdep key
// maps to Debian packages, every mapped key is declared, setup.sh installs exactly the mapped
// packages of the declared keys (and nothing it lists elsewhere), and each one is installed.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

namespace {

const std::string kRoot = COPYCAT_SOURCE_DIR;

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string Output(const std::string& command, int* code) {
  FILE* p = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  for (size_t n; (n = fread(buf.data(), 1, buf.size(), p)) > 0;) out.append(buf.data(), n);
  const int status = pclose(p);
  *code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

std::set<std::string> Lines(const std::string& text) {
  std::set<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    if (!l.empty()) lines.insert(l);
  }
  return lines;
}

TEST(Manifest, PackageXmlTheMapAndSetupAgree) {
  const std::string xml = ReadAll(kRoot + "/package.xml");
  std::set<std::string> declared;
  const std::regex dep("<((?:build_|build_export_|buildtool_|exec_|test_|doc_)?depend)>([^<]+)</\\1>");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), dep); it != std::sregex_iterator(); ++it) {
    declared.insert((*it)[2]);
  }
  ASSERT_GT(declared.size(), 20u);

  std::map<std::string, std::set<std::string>> map;
  std::istringstream tsv(ReadAll(kRoot + "/config/dependencies.tsv"));
  for (std::string line; std::getline(tsv, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto tab = line.find('\t');
    ASSERT_NE(tab, std::string::npos) << "config/dependencies.tsv: no tab in '" << line << "'";
    const std::string key = line.substr(0, tab);
    EXPECT_EQ(map.count(key), 0u) << "config/dependencies.tsv maps '" << key << "' twice";
    std::istringstream debs(line.substr(tab + 1));
    for (std::string d; debs >> d;) map[key].insert(d);
    EXPECT_FALSE(map[key].empty()) << key;
  }
  std::set<std::string> expected;
  for (const auto& key : declared) {
    EXPECT_EQ(map.count(key), 1u) << "package.xml declares '" << key
                                  << "', config/dependencies.tsv does not map it";
    if (map.count(key)) expected.insert(map[key].begin(), map[key].end());
  }
  for (const auto& [key, debs] : map) {
    EXPECT_EQ(declared.count(key), 1u)
        << "config/dependencies.tsv maps '" << key << "', package.xml does not declare it";
  }

  int code = 0;
  const std::set<std::string> installs =
      Lines(Output("bash '" + kRoot + "/scripts/setup.sh' --print-packages", &code));
  EXPECT_EQ(code, 0);
  EXPECT_EQ(installs, expected);
  // The one apt-get install in setup.sh installs that list, nothing written beside it.
  const std::string setup = ReadAll(kRoot + "/scripts/setup.sh");
  const std::regex install("apt-get install[^\\n]*");
  std::vector<std::string> calls;
  for (auto it = std::sregex_iterator(setup.begin(), setup.end(), install); it != std::sregex_iterator();
       ++it) {
    calls.push_back(it->str());
  }
  ASSERT_EQ(calls.size(), 1u);
  EXPECT_NE(calls[0].find("\"${missing[@]}\""), std::string::npos) << calls[0];
  // setup.sh ran before the tests: each package is a real, installed one.
  for (const auto& deb : expected) {
    const std::string status = Output("dpkg-query -W -f='${Status}' " + deb + " 2>/dev/null", &code);
    EXPECT_EQ(status, "install ok installed") << deb;
  }
  // The tools the README and docs/ros.md use are among them.
  for (const char* tool : {"rosbash", "python3-sensor-msgs", "python3-tf2-ros", "python3-roslaunch"}) {
    EXPECT_EQ(expected.count(tool), 1u) << tool;
  }
}

}  // namespace
