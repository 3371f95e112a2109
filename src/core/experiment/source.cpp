#include "copycat/experiment/source.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "copycat/common/check.h"
#include "copycat/common/options.h"
#include "copycat/common/paths.h"
#include "copycat/sim/env.h"

namespace copycat::experiment {

void DemoSourceOptions::Validate() const {
  COPYCAT_CHECK_ARG(!expert.empty() && expert.find('/') == std::string::npos, "source.expert is '", expert,
                    "'; expected the name of a checkpoint in experts/<robot>/ (e.g. cs294, gym_skip, expert)");
  COPYCAT_CHECK_ARG(record_transitions >= 1, "source.record_transitions is ", record_transitions,
                    "; expected >= 1");
}

DemoSource DemoSource::Load(const std::string& name) {
  const std::string rel = "config/sources/" + name + ".yaml";
  const std::string path = DataRoot() + "/" + rel;
  if (!FileExists(path)) {
    std::string known;
    for (const auto& f : std::filesystem::directory_iterator(DataRoot() + "/config/sources")) {
      if (f.path().extension() == ".yaml") known += (known.empty() ? "" : ", ") + f.path().stem().string();
    }
    throw InvalidArgument(StrCat("unknown demonstration source '", name, "' (no ", rel, "); known: ", known));
  }
  DemoSource s;
  s.name = name;
  s.options = LoadOptionsFile<DemoSourceOptions>(path, "source");
  s.options.Validate();
  return s;
}

std::string DemoSource::ExpertPath(const std::string& robot) const {
  sim::EnvOptions env;
  env.robot = robot;
  env.Validate();  // an unknown robot is named as such, with the known ones
  return FindDataFile("experts/" + robot + "/" + options.expert + ".ckpt");
}

int64_t DemoSource::RecordTransitions(int64_t train_size) const {
  if (options.split == data::DataSplit::kTrajectory) return train_size;
  const int64_t test = std::max<int64_t>(640, std::llround(0.2 * train_size));
  // 5% on top covers the first step of every episode, which starts no window.
  return std::max(options.record_transitions, (train_size + test) * 105 / 100);
}

void DemoSource::Apply(int64_t train_size, il::TrainOptions* t) const {
  t->split = options.split;
  t->normalization = options.normalization;
  if (options.split == data::DataSplit::kWindow) {
    t->train_windows = train_size;
    t->test_windows = 0;  // max(640, test_fraction x train_windows)
  }
}

}  // namespace copycat::experiment
