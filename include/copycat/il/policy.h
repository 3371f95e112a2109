// A trained imitation policy as it is saved, loaded and served: the network (FCA family),
// per-dimension input normalisation, and what it expects (robot, observation mode, history
// length, sizes), all in one checkpoint with the resolved options.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "copycat/il/fca.h"
#include "copycat/nn/checkpoint.h"
#include "copycat/sim/env.h"
#include "copycat/sim/robot_file.h"
#include "copycat/sim/rollout.h"

namespace copycat::il {

struct PolicyInfo {
  std::string method = "fca";  // bc_so, bc_oh, fca, ...
  std::string robot = "hopper";
  sim::ObsMode obs_mode = sim::ObsMode::kPositions;
  int history = 2;  // observations per window, oldest first
  int obs_dim = 0;  // one observation
  int act_dim = 0;
  // A robot file's robot: the observed joints in the window's order (`observe`, then
  // `<joint>/velocity` for each of `observe_velocities`) and the commanded actuators. Empty for
  // the six gym robots and for policies trained before they were kept.
  std::vector<std::string> joints, commands;

  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("method", self.method);
    v("robot", self.robot);
    v("obs_mode", self.obs_mode);
    v("history", self.history);
    v("obs_dim", self.obs_dim);
    v("act_dim", self.act_dim);
    v("joints", self.joints);
    v("commands", self.commands);
  }
  void Validate() const;
  int input_dim() const { return history * obs_dim; }
};

// x_normalised = (x - mean) / std, per input dimension of the window.
struct Normalizer {
  nn::Mat mean, std;  // input_dim x 1
  void Apply(const nn::Mat& x, nn::Mat* out) const;
};

// The observation window a policy acts on, oldest first. At an episode's start the window
// is filled with the first observation (edge padding), as the authors' StackMode does.
class HistoryWindow {
 public:
  HistoryWindow(int history, int obs_dim)
      : history_(history), obs_dim_(obs_dim), window_(history * obs_dim, 1) {}
  void Reset(const double* first_obs);
  void Push(const double* obs);  // drops the oldest observation
  const nn::Mat& window() const { return window_; }

 private:
  int history_, obs_dim_;
  nn::Mat window_;
};

class Policy {
 public:
  Policy(const PolicyInfo& info, const FcaOptions& options, uint64_t seed);

  // Deterministic action for each column of `window` (input_dim x B, raw observations).
  const nn::Mat& Act(const nn::Mat& window);

  void Save(const std::string& path, const std::string& extra_metadata = "");
  // What Save writes, before it is written (a training state adds to it).
  nn::Checkpoint ToCheckpoint(const std::string& extra_metadata = "");
  // Throws InvalidArgument naming the file and the problem (see nn::Checkpoint), or a
  // checkpoint of another kind / inconsistent metadata.
  static std::unique_ptr<Policy> Load(const std::string& path);
  static std::unique_ptr<Policy> FromCheckpoint(const nn::Checkpoint& ckpt);

  const PolicyInfo& info() const { return info_; }
  FcaModel& model() { return model_; }
  Normalizer& normalizer() { return normalizer_; }

 private:
  PolicyInfo info_;
  FcaModel model_;
  Normalizer normalizer_;
  nn::Mat scratch_;
};

// A policy acting tick by tick on its history window, written once for every loop that runs
// one (evaluation's and CCIL's rollouts, DAgger's, policy_node's): the window is reset at an
// episode's first observation (edge padding) and pushed at every later one. Switch() puts
// another policy in control between two ticks; the window carries over when it has the same
// history and observation size (bumpless), else it starts again at the next observation.
class PolicyRunner {
 public:
  explicit PolicyRunner(Policy& policy);
  void Observe(const double* obs, bool episode_start);
  const nn::Mat& Act();  // the policy's action on the current window (act_dim x 1)
  void Switch(Policy& policy);
  Policy& policy() const { return *policy_; }
  bool started() const { return started_; }
  const nn::Mat& window() const { return window_.window(); }

 private:
  Policy* policy_;
  HistoryWindow window_;
  bool started_ = false;
};

// An imitation policy acting on its observation window in an environment, step by step (the
// window reset at each episode's first observation, pushed at every later step): how every
// rollout of a policy runs, evaluation's and CCIL's intervention's. Over a policy held
// elsewhere (it acts with the policy as it is; one worker thread, since the policy is shared),
// or one it loads from `path` (one per worker thread).
std::unique_ptr<sim::Actor> MakePolicyActor(Policy& policy);
std::unique_ptr<sim::Actor> MakePolicyActor(const std::string& path);

// The joints and commands of a robot file, as PolicyInfo keeps them.
void SetRobotFileNames(const sim::RobotFile& robot, PolicyInfo* info);
// Why a policy cannot drive the robot of `robot` (empty: it can): another robot, other sizes, or
// an observed joint or command that is not the robot file's (named, with the file's).
std::string RobotFileMismatch(const PolicyInfo& policy, const sim::RobotFile& robot);

}  // namespace copycat::il
