#include "copycat/common/options.h"

#include <dirent.h>
#include <gtest/gtest.h>

#include <fstream>

#include "copycat/common/paths.h"
#include "copycat/experiment/experiment.h"
#include "copycat/experiment/source.h"
#include "copycat/il/dagger.h"
#include "copycat/il/trainer.h"
#include "copycat/rl/trpo.h"
#include "copycat/sim/env.h"

namespace copycat {
namespace {

using sim::EnvOptions;

std::string ErrorOf(const std::string& yaml) {
  try {
    LoadOptions<EnvOptions>(YAML::Load(yaml), "env");
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

TEST(Options, MissingKeysKeepTheDefaults) {
  const EnvOptions o = LoadOptions<EnvOptions>(YAML::Load("robot: ant"), "env");
  EXPECT_EQ(o.robot, "ant");
  EXPECT_EQ(o.protocol, sim::Protocol::kPaper);
  EXPECT_EQ(o.frame_skip, 0);
}

TEST(Options, UnknownKeyIsAnErrorThatListsTheKnownKeys) {
  const std::string e = ErrorOf("robot: ant\nframeskip: 2\n");
  EXPECT_NE(e.find("unknown key 'frameskip'"), std::string::npos) << e;
  EXPECT_NE(e.find("frame_skip"), std::string::npos) << e;
}

TEST(Options, WrongTypesAndValuesNameTheKey) {
  std::string e = ErrorOf("frame_skip: two");
  EXPECT_NE(e.find("env.frame_skip"), std::string::npos) << e;
  EXPECT_NE(e.find("integer"), std::string::npos) << e;
  e = ErrorOf("protocol: gymnasium");
  EXPECT_NE(e.find("env.protocol"), std::string::npos) << e;
  EXPECT_NE(e.find("gym, paper"), std::string::npos) << e;
  e = ErrorOf("robot: spider");
  EXPECT_NE(e.find("spider"), std::string::npos) << e;
  e = ErrorOf("[1, 2]");
  EXPECT_NE(e.find("expected a map"), std::string::npos) << e;
}

TEST(Options, SaveThenLoadRoundTrips) {
  EnvOptions o;
  o.robot = "humanoid";
  o.protocol = sim::Protocol::kGym;
  o.frame_skip = 3;
  o.contact_forces = sim::ContactForces::kZero;
  const EnvOptions back = LoadOptions<EnvOptions>(SaveOptions(o), "env");
  EXPECT_EQ(OptionsToYamlString(back), OptionsToYamlString(o));
  EXPECT_EQ(back.contact_forces, sim::ContactForces::kZero);
}

TEST(Options, FileSectionRejectsOtherTopLevelKeys) {
  const std::string path = ::testing::TempDir() + "/env_section.yaml";
  {
    std::ofstream f(path);
    f << "env:\n  robot: reacher\nextra: 1\n";
  }
  EXPECT_THROW(LoadOptionsFile<EnvOptions>(path, "env"), InvalidArgument);
  EXPECT_THROW(LoadOptionsFile<EnvOptions>("/nonexistent.yaml", "env"), InvalidArgument);
}

// Loads every .yaml file of a shipped config directory as T (section `section`).
template <typename T>
int LoadAll(const std::string& relative, const std::string& section) {
  const std::string dir = DataRoot() + "/" + relative;
  DIR* d = opendir(dir.c_str());
  EXPECT_NE(d, nullptr) << dir;
  if (d == nullptr) return 0;
  int loaded = 0;
  while (dirent* entry = readdir(d)) {
    const std::string name = entry->d_name;
    if (name.size() < 5 || name.substr(name.size() - 5) != ".yaml") continue;
    EXPECT_NO_THROW(LoadOptionsFile<T>(dir + "/" + name, section)) << relative << "/" << name;
    ++loaded;
  }
  closedir(d);
  return loaded;
}

// Every shipped config file loads (unknown keys or bad values would throw).
TEST(Options, EveryShippedConfigLoads) {
  EXPECT_EQ(LoadAll<EnvOptions>("config/envs", "env"), 6);
  EXPECT_GE(LoadAll<rl::TrpoOptions>("config/experts", "trpo"), 6);
  EXPECT_EQ(LoadAll<rl::TrpoOptions>("config/experts/gym_skip", "trpo"), 2);
  EXPECT_GE(LoadAll<experiment::DemoSourceOptions>("config/sources", "source"), 6);
  // One config per method (config/methods/<method>.yaml).
  EXPECT_EQ(LoadAll<il::TrainOptions>("config/methods", "train"), static_cast<int>(il::MethodNames().size()));
  EXPECT_EQ(LoadAll<il::FcaOptions>("config/methods/robots", "model"), 6);
  EXPECT_EQ(LoadAll<il::DaggerOptions>("config/online", "dagger"), 1);
  EXPECT_GE(LoadAll<experiment::ExperimentOptions>("config/experiments", "experiment"), 7);
}

}  // namespace
}  // namespace copycat
