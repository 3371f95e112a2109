#include "trpo_bench.h"

#include <cmath>
#include <cstdio>
#include <memory>

#include "bench_util.h"
#include "copycat/common/paths.h"
#include "copycat/common/table.h"
#include "copycat/eval/evaluate.h"
#include "copycat/rl/trpo.h"

namespace copycat::bench {
namespace {

constexpr double kPaperHopperRow = 1780;  // paper Table 1, RL expert
// OpenAI Baselines trpo_mpi at 1M steps, gym protocol (gym_mujoco_spec.md, section 6A).
constexpr double kBaselinesHopper1M = 1912.9;

double EvaluatePaper(rl::GaussianPolicy& pi, int episodes, sim::Protocol protocol) {
  return eval::EvaluatePolicy(pi, "hopper", protocol, episodes, 1234).mean;
}

}  // namespace

int RunTrpoBench(const TrpoBenchOptions& o, std::ostream& out, std::ostream& log) {
  // The shipped recipe: gym-protocol training, then fine-tuning under the paper protocol.
  const rl::TrpoOptions stage1 =
      LoadOptionsFile<rl::TrpoOptions>(FindDataFile("config/experts/hopper.yaml"), "trpo");
  const rl::TrpoOptions stage2 =
      LoadOptionsFile<rl::TrpoOptions>(FindDataFile("config/experts/hopper_paper_finetune.yaml"), "trpo");
  Table curve(
      {"stage", "env steps", "train wall min", "batch return (stochastic)", "deterministic paper return"});
  double train_s = 0, minutes_to_row = -1, last_batch = std::nan("");
  const std::string tmp = "/tmp/copycat_bench_trpo_stage1.ckpt";
  auto run = [&](rl::Trpo& trpo, const char* stage, int64_t budget_steps, int eval_every) {
    int64_t next_mark = 0;
    while (train_s / 60 < o.max_minutes && trpo.env_steps() < budget_steps) {
      const double t0 = NowSeconds();
      const rl::IterationStats s = trpo.Iterate();
      train_s += NowSeconds() - t0;
      if (s.episodes > 0) last_batch = s.mean_return;
      if (s.iteration % eval_every != 0) continue;
      const double paper = EvaluatePaper(trpo.policy(), o.eval_episodes, sim::Protocol::kPaper);
      log << Format("bench trpo: %s %lld steps, %.1f min, batch return %.0f, paper return %.0f\n", stage,
                    static_cast<long long>(s.env_steps), train_s / 60, last_batch, paper);
      const bool reached = paper >= kPaperHopperRow;
      if (s.env_steps >= next_mark || reached) {
        curve.AddRow({stage, std::to_string(s.env_steps), Format("%.2f", train_s / 60),
                      Format("%.0f", last_batch), Format("%.0f", paper)});
        next_mark += 500000;
      }
      if (reached) {
        minutes_to_row = train_s / 60;
        return true;
      }
    }
    return false;
  };
  int64_t steps1 = 0, steps2 = 0;
  {
    rl::Trpo trpo(stage1);
    if (!run(trpo, "gym", 2000000, o.eval_every)) {
      trpo.SaveExpert(tmp);
    }
    steps1 = trpo.env_steps();
  }
  if (minutes_to_row < 0) {
    rl::Trpo trpo(stage2);
    trpo.InitPolicyFrom(tmp);
    run(trpo, "paper fine-tune", stage2.total_env_steps, 5);
    steps2 = trpo.env_steps();
  }
  std::remove(tmp.c_str());
  const double sps = (steps1 + steps2) / train_s;
  out << "## TRPO on Hopper: the shipped recipe, timed (seed 0)\n\n"
      << "Stage 1: config/experts/hopper.yaml (gym protocol) for 2M steps; stage 2:\n"
      << "config/experts/hopper_paper_finetune.yaml from stage 1's policy. Training wall time\n"
      << "only (the 5-episode paper-protocol checks are not counted).\n\n"
      << curve.ToMarkdown() << "\n"
      << Format("Reference: OpenAI Baselines trpo_mpi, Hopper-v2 at 1M steps: %.0f (gym protocol).\n",
                kBaselinesHopper1M)
      << Format("Paper RL-expert row (paper protocol): %.0f; %s of training (%lld + %lld env steps).\n\n",
                kPaperHopperRow,
                minutes_to_row < 0 ? "not reached within the budget"
                                   : Format("reached after %.2f min", minutes_to_row).c_str(),
                static_cast<long long>(steps1), static_cast<long long>(steps2))
      << Format("RESULT trpo_env_steps_per_s=%.0f hopper_minutes_to_paper_row=%.2f\n", sps, minutes_to_row);
  return 0;
}

}  // namespace copycat::bench
