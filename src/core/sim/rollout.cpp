#include "copycat/sim/rollout.h"

#include <cmath>

#include "copycat/common/progress.h"
#include "copycat/common/thread_pool.h"

namespace copycat::sim {

std::vector<EpisodeResult> RunEpisodes(const sim::EnvOptions& options, int episodes, uint64_t seed,
                                       int threads, const std::function<std::unique_ptr<Actor>()>& make_actor,
                                       bool record_actions, Progress* progress) {
  std::vector<EpisodeResult> results(episodes);
  const sim::SharedMjModel model = sim::LoadEnvModel(options);
  ThreadPool pool(threads);
  pool.ParallelFor(episodes, [&](int begin, int end) {
    sim::Env env(options, model);
    std::unique_ptr<Actor> actor = make_actor();
    std::vector<double> action(env.action_dim());
    for (int e = begin; e < end; ++e) {
      env.Reset(MixSeed(seed, static_cast<uint64_t>(e)));
      actor->BeginEpisode(env);
      const double start_x = env.task().ForwardPosition(*env.model(), *env.data());
      EpisodeResult& r = results[e];
      const int max_steps = env.timing().max_episode_steps;
      if (record_actions) {
        r.actions.resize(env.action_dim(), max_steps);
        r.observations.resize(static_cast<Eigen::Index>(env.Observe(sim::ObsMode::kPositions).size()),
                              max_steps);
        r.rewards.resize(max_steps);
      }
      for (;;) {
        if (record_actions) env.Observe(sim::ObsMode::kPositions, r.observations.col(r.length).data());
        actor->Act(env, action.data());
        if (record_actions)
          r.actions.col(r.length) = Eigen::Map<const Eigen::VectorXd>(action.data(), env.action_dim());
        const sim::StepResult s = env.Step(action);
        if (record_actions) r.rewards(r.length) = s.reward;
        r.episode_return += s.reward;
        ++r.length;
        if (s.done()) {
          r.terminated = s.terminated;
          r.forward_speed = (env.task().ForwardPosition(*env.model(), *env.data()) - start_x) /
                            (r.length * env.timing().dt_s);
          if (record_actions) {
            r.actions.conservativeResize(Eigen::NoChange, r.length);
            r.observations.conservativeResize(Eigen::NoChange, r.length);
            r.rewards.conservativeResize(r.length);
          }
          break;
        }
      }
      if (progress != nullptr) progress->Add(1);
    }
  });
  return results;
}

ReturnStats Summarize(const std::vector<EpisodeResult>& results) {
  ReturnStats s;
  if (results.empty()) return s;
  s.min = s.max = results[0].episode_return;
  for (const auto& r : results) {
    s.mean += r.episode_return;
    s.mean_length += r.length;
    s.mean_forward_speed += r.forward_speed;
    s.min = std::min(s.min, r.episode_return);
    s.max = std::max(s.max, r.episode_return);
  }
  s.mean /= results.size();
  s.mean_length /= results.size();
  s.mean_forward_speed /= results.size();
  for (const auto& r : results) s.std += (r.episode_return - s.mean) * (r.episode_return - s.mean);
  s.std = std::sqrt(s.std / results.size());
  return s;
}

}  // namespace copycat::sim
