#include "copycat/sim/vec_env.h"

#include "copycat/common/check.h"

namespace copycat::sim {

VecEnv::VecEnv(const EnvOptions& options, int num_envs, int num_threads, bool auto_reset)
    : pool_(num_threads), auto_reset_(auto_reset) {
  COPYCAT_CHECK_ARG(num_envs >= 1, "vec env: num_envs is ", num_envs, "; expected >= 1");
  const SharedMjModel model = LoadEnvModel(options);
  envs_.reserve(num_envs);
  for (int i = 0; i < num_envs; ++i) envs_.emplace_back(options, model);
  const int nf = obs_dim(ObsMode::kFull), np = obs_dim(ObsMode::kPositions);
  obs_full_.assign(static_cast<size_t>(num_envs) * nf, 0.0);
  final_full_ = obs_full_;
  obs_pos_.assign(static_cast<size_t>(num_envs) * np, 0.0);
  final_pos_ = obs_pos_;
  results_.assign(num_envs, StepResult{});
  episode_steps_.assign(num_envs, 0);
}

void VecEnv::ObserveInto(int i, std::vector<double>& full, std::vector<double>& pos) const {
  const Env& e = envs_[i];
  e.Observe(ObsMode::kFull, full.data() + static_cast<size_t>(i) * e.obs_dim(ObsMode::kFull));
  e.Observe(ObsMode::kPositions, pos.data() + static_cast<size_t>(i) * e.obs_dim(ObsMode::kPositions));
}

void VecEnv::Reset(uint64_t seed) {
  pool_.ParallelFor(num_envs(), [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      envs_[i].Reset(MixSeed(seed, static_cast<uint64_t>(i)));
      ObserveInto(i, obs_full_, obs_pos_);
      results_[i] = StepResult{};
      episode_steps_[i] = 0;
    }
  });
}

void VecEnv::Step(const double* actions, int size) {
  const int nu = action_dim();
  COPYCAT_CHECK_ARG(size == num_envs() * nu, "vec env: actions have ", size, " elements; expected ",
                    num_envs(), " copies x ", nu);
  pool_.ParallelFor(num_envs(), [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      Env& e = envs_[i];
      try {
        results_[i] = e.Step(actions + static_cast<size_t>(i) * nu, nu);
      } catch (const InvalidArgument& ex) {
        throw InvalidArgument(StrCat("vec env copy ", i, ": ", ex.what()));
      }
      episode_steps_[i] = e.episode_step();
      if (results_[i].done()) {
        ObserveInto(i, final_full_, final_pos_);
        if (auto_reset_) e.Reset();
      }
      ObserveInto(i, obs_full_, obs_pos_);
    }
  });
}

std::vector<std::string> VecEnv::SaveStates() const {
  std::vector<std::string> out;
  for (const auto& e : envs_) out.push_back(e.SaveState());
  return out;
}

void VecEnv::RestoreStates(const std::vector<std::string>& states) {
  COPYCAT_CHECK_ARG(states.size() == envs_.size(), "vec env: ", states.size(), " saved states for ",
                    envs_.size(), " copies");
  for (int i = 0; i < num_envs(); ++i) {
    envs_[i].RestoreState(states[i]);
    episode_steps_[i] = envs_[i].episode_step();
    ObserveInto(i, obs_full_, obs_pos_);
  }
}

}  // namespace copycat::sim
