// The `copycat` executable end to end: exit codes, stdout/stderr separation, messages.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

namespace {

struct CliRun {
  int code = -1;
  std::string out;  // stdout only; stderr goes to a file
  std::string err;
};

CliRun Copycat(const std::string& args) {
  const std::string err_path = ::testing::TempDir() + "/cli_test_stderr.txt";
  const std::string cmd = std::string(COPYCAT_CLI) + " " + args + " 2>" + err_path;
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (FILE* f = fopen(err_path.c_str(), "r")) {
    while ((n = fread(buf.data(), 1, buf.size(), f)) > 0) r.err.append(buf.data(), n);
    fclose(f);
  }
  return r;
}

TEST(Cli, HelpListsTheCommands) {
  const CliRun r = Copycat("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("envs"), std::string::npos);
  EXPECT_NE(r.out.find("bench"), std::string::npos);
  EXPECT_EQ(Copycat("envs --help").code, 0);
  EXPECT_EQ(Copycat("bench --help").code, 0);
}

TEST(Cli, EnvsPrintsOneRowPerRobot) {
  const CliRun r = Copycat("envs");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* robot : {"hopper", "walker2d", "half_cheetah", "ant", "humanoid", "reacher"}) {
    EXPECT_NE(r.out.find(std::string("| ") + robot), std::string::npos) << robot;
  }
  EXPECT_NE(r.out.find("skip 1, dt 0.002 s, limit 2000, reward x 0.25"), std::string::npos);
}

TEST(Cli, EnvsCheckPasses) {
  const CliRun r = Copycat("envs --check --steps 100");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("all robots OK"), std::string::npos);
}

TEST(Cli, RolloutIsSeededCsv) {
  const CliRun a = Copycat("envs --rollout hopper --protocol gym --steps 5 --seed 3");
  ASSERT_EQ(a.code, 0) << a.err;
  std::istringstream lines(a.out);
  std::string header, line;
  std::getline(lines, header);
  EXPECT_EQ(header.rfind("step,a0,a1,a2,reward,done,o0,", 0), 0u) << header;
  int rows = 0, fields = 0;
  while (std::getline(lines, line)) {
    ++rows;
    fields = 1;
    for (char c : line) fields += c == ',';
  }
  EXPECT_EQ(rows, 5);
  EXPECT_EQ(fields, 1 + 3 + 2 + 11);
  EXPECT_EQ(a.out, Copycat("envs --rollout hopper --protocol gym --steps 5 --seed 3").out);
  EXPECT_NE(a.out, Copycat("envs --rollout hopper --protocol gym --steps 5 --seed 4").out);
}

TEST(Cli, BadInputIsAClearErrorOnStderr) {
  CliRun r = Copycat("envs --rollout spider");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("unknown robot 'spider'"), std::string::npos) << r.err;
  r = Copycat("envs --bogus");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("unknown option '--bogus'"), std::string::npos) << r.err;
  r = Copycat("envs --rollout hopper --steps many");
  EXPECT_NE(r.err.find("--steps is 'many'; expected an integer"), std::string::npos) << r.err;
  r = Copycat("envs --rollout hopper --protocol gymnasium");
  EXPECT_NE(r.err.find("gym, paper"), std::string::npos) << r.err;
  EXPECT_EQ(Copycat("frobnicate").code, 2);
}

TEST(Cli, RecordTrainEvaluateChain) {
  const std::string dir = ::testing::TempDir() + "/cli_chain";
  const std::string expert = std::string(COPYCAT_SOURCE_DIR) + "/experts/hopper/expert.ckpt";
  CliRun r = Copycat("record --env hopper --expert " + expert + " --transitions 300 --seed 1 --out " + dir +
                     "/d.bag");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("recorded hopper"), std::string::npos);
  r = Copycat("train --method bc_oh --demos " + dir + "/d.bag --iterations 200 --out " + dir + "/p.ckpt");
  ASSERT_EQ(r.code, 0) << r.err;
  r = Copycat("evaluate --policy " + dir + "/p.ckpt --episodes 2 --predictability --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("{\"policy\"", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("\"robot\": \"hopper\""), std::string::npos);
  EXPECT_NE(r.out.find("\"action_predictability_mse\": "), std::string::npos) << r.out;
  // Valid JSON (yaml-cpp reads JSON): a locomotion robot reports a finite forward speed.
  const YAML::Node j = YAML::Load(r.out);
  EXPECT_EQ(j["episodes"].as<int>(), 2);
  EXPECT_TRUE(std::isfinite(j["mean_forward_speed"].as<double>())) << r.out;
  EXPECT_TRUE(std::isfinite(j["action_predictability_mse"].as<double>())) << r.out;
  // Reacher does not travel: null, not a bare nan.
  r = Copycat("evaluate --policy " + std::string(COPYCAT_SOURCE_DIR) +
              "/experts/reacher/expert.ckpt --episodes 1 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(YAML::Load(r.out)["mean_forward_speed"].IsNull()) << r.out;
  // Bad inputs: an unknown method, a missing bag, an expert for another robot.
  r = Copycat("train --method gail --demos " + dir + "/d.bag");
  EXPECT_NE(r.err.find("config/methods/gail.yaml"), std::string::npos) << r.err;
  r = Copycat("train --method fca --demos " + dir + "/nope.bag");
  EXPECT_NE(r.err.find("nope.bag"), std::string::npos) << r.err;
  r = Copycat("record --env walker2d --expert " + expert + " --out " + dir + "/w.bag");
  EXPECT_NE(r.err.find("is for 'hopper'"), std::string::npos) << r.err;
  EXPECT_EQ(r.code, 1);
}

}  // namespace
