#include "trpo_bench.h"

#include <cmath>
#include <memory>

#include "bench_util.h"
#include "copycat/common/paths.h"
#include "copycat/common/table.h"
#include "copycat/eval/rollout.h"
#include "copycat/rl/trpo.h"

namespace copycat::bench {
namespace {

constexpr double kPaperHopperRow = 1780;  // paper Table 1, RL expert
// OpenAI Baselines trpo_mpi at 1M steps, gym protocol (gym_mujoco_spec.md, section 6A).
constexpr double kBaselinesHopper1M = 1912.9;

class PolicyActor : public eval::Actor {
 public:
  explicit PolicyActor(rl::GaussianPolicy& pi) : pi_(pi) {}
  void BeginEpisode(const sim::Env& env) override { obs_.resize(env.obs_dim(sim::ObsMode::kFull)); }
  void Act(const sim::Env& env, double* action) override {
    env.Observe(sim::ObsMode::kFull, obs_.data());
    pi_.ActDeterministic(obs_.data(), action);
  }

 private:
  rl::GaussianPolicy& pi_;
  std::vector<double> obs_;
};

double EvaluatePaper(rl::GaussianPolicy& pi, int episodes, sim::Protocol protocol) {
  sim::EnvOptions env;
  env.robot = "hopper";
  env.protocol = protocol;
  env.clip_actions = true;
  // One thread: the actor shares the trainer's policy object.
  const auto results = eval::RunEpisodes(env, episodes, 1234, 1, [&] { return std::make_unique<PolicyActor>(pi); });
  return eval::Summarize(results).mean;
}

}  // namespace

int RunTrpoBench(const TrpoBenchOptions& o, std::ostream& out, std::ostream& log) {
  const rl::TrpoOptions options =
      LoadOptionsFile<rl::TrpoOptions>(FindDataFile("config/experts/hopper.yaml"), "trpo");
  rl::Trpo trpo(options);
  Table curve({"env steps", "train wall min", "batch return (stochastic, gym)",
               "deterministic gym return", "deterministic paper return"});
  double train_s = 0, minutes_to_row = -1, last_batch = std::nan("");
  int64_t next_mark = 0;
  while (train_s / 60 < o.max_minutes && trpo.env_steps() < options.total_env_steps) {
    const double t0 = NowSeconds();
    const rl::IterationStats s = trpo.Iterate();
    train_s += NowSeconds() - t0;
    if (s.episodes > 0) last_batch = s.mean_return;
    if (s.iteration % o.eval_every != 0) continue;
    const double paper = EvaluatePaper(trpo.policy(), o.eval_episodes, sim::Protocol::kPaper);
    log << Format("bench trpo: %lld steps, %.1f min, batch return %.0f, paper return %.0f\n",
                  static_cast<long long>(s.env_steps), train_s / 60, last_batch, paper);
    const bool reached = paper >= kPaperHopperRow && minutes_to_row < 0;
    if (s.env_steps >= next_mark || reached) {
      const double gym = EvaluatePaper(trpo.policy(), o.eval_episodes, sim::Protocol::kGym);
      curve.AddRow({std::to_string(s.env_steps), Format("%.2f", train_s / 60), Format("%.0f", last_batch),
                    Format("%.0f", gym), Format("%.0f", paper)});
      next_mark += 250000;
    }
    if (reached) {
      minutes_to_row = train_s / 60;
      break;
    }
  }
  const double sps = trpo.env_steps() / train_s;
  out << "## TRPO on Hopper (config/experts/hopper.yaml, seed 0, gym protocol training)\n\n"
      << curve.ToMarkdown() << "\n"
      << Format("Reference: OpenAI Baselines trpo_mpi, Hopper-v2 at 1M steps: %.0f (gym protocol).\n",
                kBaselinesHopper1M)
      << Format("Paper RL-expert row (paper protocol): %.0f; reached after %s of training.\n\n", kPaperHopperRow,
                minutes_to_row < 0 ? "not within the budget" : Format("%.2f min", minutes_to_row).c_str())
      << Format("RESULT trpo_env_steps_per_s=%.0f hopper_minutes_to_paper_row=%.2f\n", sps, minutes_to_row);
  return 0;
}

}  // namespace copycat::bench
