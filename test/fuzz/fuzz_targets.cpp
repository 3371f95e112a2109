#include "fuzz_targets.h"

#include <yaml-cpp/yaml.h>

#include <string>

#include "copycat/common/check.h"
#include "copycat/common/options.h"
#include "copycat/experiment/experiment.h"
#include "copycat/experiment/source.h"
#include "copycat/il/dagger.h"
#include "copycat/il/policy.h"
#include "copycat/il/trainer.h"
#include "copycat/nn/checkpoint.h"
#include "copycat/rl/trpo.h"
#include "copycat/sim/env.h"

namespace copycat::fuzz {
namespace {

template <typename F>
void Expected(F&& f) {
  try {
    f();
  } catch (const InvalidArgument&) {
  } catch (const FailedPrecondition&) {
  } catch (const YAML::Exception&) {
  }
}

template <typename T>
void Load(const YAML::Node& root, const char* section) {
  Expected([&] {
    const T o = LoadOptions<T>(root[section], section);
    o.Validate();
  });
}

}  // namespace

void Checkpoint(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  Expected([&] {
    const nn::Checkpoint c = nn::Checkpoint::Parse(bytes, "fuzz");
    if (c.kind.rfind("policy/", 0) == 0) {
      auto p = il::Policy::FromCheckpoint(c);
      nn::Mat window = nn::Mat::Zero(p->info().input_dim(), 1);
      p->Act(window);
    }
  });
}

void Options(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception&) {
    return;
  }
  if (!root.IsMap()) return;
  Load<sim::EnvOptions>(root, "env");
  Load<il::TrainOptions>(root, "train");
  Load<rl::TrpoOptions>(root, "trpo");
  Load<experiment::ExperimentOptions>(root, "experiment");
  Load<experiment::DemoSourceOptions>(root, "source");
  Load<il::DaggerOptions>(root, "dagger");
}

}  // namespace copycat::fuzz
