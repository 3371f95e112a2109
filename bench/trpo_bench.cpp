#include "trpo_bench.h"

#include <cmath>
#include <cstdio>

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

}  // namespace

int RunTrpoBench(const TrpoBenchOptions& o, std::ostream& out, std::ostream& log) {
  // The shipped recipe (scripts/train_experts.sh): gym-protocol training, then fine-tuning
  // under the paper protocol, each checked at its checkpoints as train-expert checks them.
  const rl::TrpoOptions stage1 =
      LoadOptionsFile<rl::TrpoOptions>(FindDataFile("config/experts/hopper.yaml"), "trpo");
  const rl::TrpoOptions stage2 =
      LoadOptionsFile<rl::TrpoOptions>(FindDataFile("config/experts/hopper_paper_finetune.yaml"), "trpo");
  Table curve({"stage", "env steps", "train min", "wall min", "batch return (stochastic)",
               "paper return, 5-episode check", "paper return, confirmed"});
  const double start = NowSeconds();
  double train_s = 0, minutes_to_row = -1, confirmed = std::nan(""), last_batch = std::nan("");
  int64_t steps = 0;
  const std::string tmp = "/tmp/copycat_bench_trpo_stage1.ckpt";
  auto wall_minutes = [&] { return (NowSeconds() - start) / 60; };
  auto run = [&](rl::Trpo& trpo, const char* stage) {
    int64_t next_row = 0;
    const int64_t before = trpo.env_steps();
    while (wall_minutes() < o.max_minutes && trpo.env_steps() < trpo.options().total_env_steps) {
      const double t0 = NowSeconds();
      const rl::IterationStats s = trpo.Iterate();
      train_s += NowSeconds() - t0;
      if (s.episodes > 0) last_batch = s.mean_return;
      if (s.iteration % trpo.options().checkpoint_every != 0) continue;
      const double check = eval::SelectionReturn(trpo.policy(), "hopper");
      std::string confirm = "-";
      if (check >= kPaperHopperRow) {
        const double c =
            eval::EvaluatePolicy(trpo.policy(), "hopper", sim::Protocol::kPaper, o.confirm_episodes, 0).mean;
        confirm = Format("%.1f", c);
        if (c >= kPaperHopperRow) confirmed = c;
      }
      log << Format("bench trpo: %s %lld steps, %.1f min, batch %.0f, check %.0f, confirmed %s\n", stage,
                    static_cast<long long>(s.env_steps), wall_minutes(), last_batch, check, confirm.c_str());
      if (s.env_steps >= next_row || confirm != "-") {
        curve.AddRow({stage, std::to_string(s.env_steps), Format("%.2f", train_s / 60),
                      Format("%.2f", wall_minutes()), Format("%.0f", last_batch), Format("%.0f", check),
                      confirm});
        next_row += 500000;
      }
      if (!std::isnan(confirmed)) {
        minutes_to_row = wall_minutes();
        break;
      }
    }
    steps += trpo.env_steps() - before;
  };
  {
    rl::Trpo trpo(stage1);
    run(trpo, "gym");
    trpo.SaveExpert(tmp);
  }
  if (minutes_to_row < 0 && wall_minutes() < o.max_minutes) {
    rl::Trpo trpo(stage2);
    trpo.InitPolicyFrom(tmp);
    run(trpo, "paper fine-tune");
  }
  std::remove(tmp.c_str());
  const double sps = steps / train_s;
  out << "## TRPO on Hopper: the shipped recipe, timed (seed 0)\n\n"
      << "Stage 1: config/experts/hopper.yaml (gym protocol); stage 2:\n"
      << "config/experts/hopper_paper_finetune.yaml from stage 1's policy. At every checkpoint\n"
      << "the 5-episode paper-protocol check train-expert selects by; a check at the row is\n"
      << Format(
             "confirmed over %d episodes (seed 0, as the expert cards). Wall time includes the checks.\n\n",
             o.confirm_episodes)
      << curve.ToMarkdown() << "\n"
      << Format("Reference: OpenAI Baselines trpo_mpi, Hopper-v2 at 1M steps: %.0f (gym protocol).\n",
                kBaselinesHopper1M)
      << Format("Paper RL-expert row (paper protocol): %.0f; %s (%lld env steps, %.2f min of training).\n\n",
                kPaperHopperRow,
                minutes_to_row < 0 ? Format("not reached within %.0f min", o.max_minutes).c_str()
                                   : Format("reached after %.2f min of wall time: %.1f over %d episodes",
                                            minutes_to_row, confirmed, o.confirm_episodes)
                                         .c_str(),
                static_cast<long long>(steps), train_s / 60)
      << Format("RESULT trpo_env_steps_per_s=%.0f hopper_minutes_to_paper_row=%.2f\n", sps, minutes_to_row);
  return 0;
}

}  // namespace copycat::bench
