// Evaluating a checkpoint, whatever it holds: a TRPO expert (full observation) or an
// imitation policy (its observation window, edge-padded at the episode start). Actions are
// clipped to the bounds.
#pragma once

#include <memory>
#include <string>

#include "copycat/eval/predictability.h"
#include "copycat/sim/rollout.h"

namespace copycat::rl {
class GaussianPolicy;
}  // namespace copycat::rl
namespace copycat::il {
class Policy;
}  // namespace copycat::il

namespace copycat::eval {

struct Evaluation {
  std::string robot;
  std::string kind;  // "expert/trpo" or "policy/<method>"
  sim::ReturnStats stats;
  std::vector<sim::EpisodeResult> episodes;
};

// Throws InvalidArgument for a checkpoint of another kind (naming it).
// With record_actions, every episode keeps the actions the policy output.
// `progress` (optional) counts the finished episodes.
Evaluation EvaluateCheckpoint(const std::string& path, sim::Protocol protocol, int episodes, uint64_t seed,
                              int threads, bool record_actions = false, Progress* progress = nullptr);

// The deterministic return of an in-memory expert policy (e.g. the one TRPO is training),
// actions clipped to the bounds. Single-threaded: the policy object is shared.
sim::ReturnStats EvaluatePolicy(rl::GaussianPolicy& policy, const std::string& robot, sim::Protocol protocol,
                           int episodes, uint64_t seed);

// The same over any environment (a robot file's, say).
sim::ReturnStats EvaluatePolicy(rl::GaussianPolicy& policy, const sim::EnvOptions& env, int episodes,
                                uint64_t seed);

// The environment expert training checks its snapshots in: the trained one under the paper
// protocol (a robot file keeps its own timing), clipped actions.
sim::EnvOptions SelectionEnv(const sim::EnvOptions& trained);
// The short check expert training keeps its best snapshot by (`copycat train-expert`,
// `copycat bench trpo`): the deterministic return in SelectionEnv over 5 episodes, seed 999.
double SelectionReturn(rl::GaussianPolicy& policy, const sim::EnvOptions& trained);
// The longer check that decides at the end of a run between that snapshot and the final
// policy (5 episodes can miss a fall in 1 of 50): 20 episodes, seed 998.
double FinalSelectionReturn(rl::GaussianPolicy& policy, const sim::EnvOptions& trained);

// The paper's final reward: the mean over the last checkpoints of a training run of each one's
// mean return (episodes seeded alike for each). `per_checkpoint` keeps every evaluation.
struct AveragedEvaluation {
  std::vector<std::string> paths;
  std::vector<Evaluation> per_checkpoint;
  double mean_return = 0;
  double std_over_checkpoints = 0;
};
AveragedEvaluation EvaluateAveraged(const std::vector<std::string>& paths, sim::Protocol protocol,
                                    int episodes, uint64_t seed, int threads, bool record_actions = false,
                                    Progress* progress = nullptr);

// An evaluation's recorded episodes as CSV, one row per step: episode, step, obs_0.. (the
// joint-position observation before the step), act_0.., reward, done (1 on the last step).
std::string TraceCsv(const Evaluation& evaluation);

// The checkpoints a training run kept for averaging: the trainer's `<stem>.<iteration>.ckpt`
// siblings of `final_path` in iteration order, then `final_path`. Throws if it is missing.
std::vector<std::string> KeptCheckpoints(const std::string& final_path);

// Action predictability (eval/predictability.h) of an evaluation's recorded actions (it
// must have been run with record_actions); NaN with fewer than 2 episodes.
double ActionPredictability(const Evaluation& ev, int epochs = 300, uint64_t seed = 0);

// The equal-sample action predictability (eval/predictability.h) of the actions recorded in
// `evaluations` (e.g. the 5 averaged checkpoints' episodes, or the expert's 50); while they hold
// too few samples, 20 more paper-protocol episodes of `pad_with` (episode seeds
// MixSeed(pad_seed, k)) are added, up to 2000 episodes. `episodes_used` (optional) gets the count.
double EqualSamplePredictability(const std::vector<const Evaluation*>& evaluations,
                                 const std::string& pad_with, uint64_t pad_seed, int epochs, uint64_t seed,
                                 const EqualSampleBudget& budget = {}, int* episodes_used = nullptr);
// The forms every caller uses: the episodes of all averaged checkpoints (padded from the last
// one), or of one evaluation of `path`; padding episodes seeded apart from `eval_seed`'s.
double EqualSamplePredictability(const AveragedEvaluation& averaged, uint64_t eval_seed, int epochs,
                                 uint64_t seed, int* episodes_used = nullptr);
double EqualSamplePredictability(const Evaluation& evaluation, const std::string& path, uint64_t eval_seed,
                                 int epochs, uint64_t seed);

// The robot a checkpoint acts on, and its kind ("expert/trpo" or "policy/<method>"). Throws
// InvalidArgument for a checkpoint of another kind (naming it).
std::string CheckpointRobot(const std::string& path, std::string* kind = nullptr);

// One actor for the checkpoint at `path` (loaded per call: one per worker thread).
std::unique_ptr<sim::Actor> MakeActor(const std::string& path);

}  // namespace copycat::eval
