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
struct Published {
  const char* robot;
  double baselines_1m;
};
constexpr Published kBaselines[] = {
    {"hopper", 1912.9}, {"walker2d", 2342.6}, {"half_cheetah", 1289.7}, {"reacher", -4.82}};

// TRPO under gym's protocol for 1M steps per robot: the training-batch return (stochastic
// policy, as Baselines reports it) at quarter marks, and the deterministic return at the end.
std::string GymCurves(const TrpoBenchOptions& o, std::ostream& log) {
  const std::vector<int64_t> marks = {o.gym_curve_steps / 4, o.gym_curve_steps / 2, 3 * o.gym_curve_steps / 4,
                                      o.gym_curve_steps};
  std::vector<std::string> header = {"robot"};
  for (int64_t m : marks) header.push_back(Format("batch return at %lldk", static_cast<long long>(m / 1000)));
  header.push_back("deterministic return (10 ep.)");
  header.push_back("Baselines trpo_mpi 1M");
  header.push_back("steps/s");
  Table t(header);
  const rl::TrpoOptions setting =
      LoadOptionsFile<rl::TrpoOptions>(FindDataFile("config/bench/trpo_gym_1m.yaml"), "trpo");
  for (const Published& p : kBaselines) {
    rl::TrpoOptions options = setting;
    options.env.robot = p.robot;
    options.total_env_steps = o.gym_curve_steps;
    rl::Trpo trpo(options);
    std::vector<std::string> row = {p.robot};
    // The mean over the iterations since the last mark (episodes ending in them).
    double sum = 0;
    int n = 0;
    size_t next = 0;
    const double t0 = NowSeconds();
    while (!trpo.Done()) {
      const rl::IterationStats s = trpo.Iterate();
      if (s.episodes > 0) {
        sum += s.mean_return;
        ++n;
      }
      if (next < marks.size() && s.env_steps >= marks[next]) {
        row.push_back(n > 0 ? Format("%.1f", sum / n) : "-");
        sum = 0;
        n = 0;
        ++next;
      }
    }
    const double rate = trpo.env_steps() / (NowSeconds() - t0);
    while (row.size() < marks.size() + 1) row.push_back("-");
    const double det = eval::EvaluatePolicy(trpo.policy(), p.robot, sim::Protocol::kGym, 10, 0).mean;
    row.push_back(Format("%.1f", det));
    row.push_back(Format("%.1f", p.baselines_1m));
    row.push_back(Format("%.0f", rate));
    log << "bench trpo: gym-protocol curve " << p.robot << " done\n";
    t.AddRow(row);
  }
  return t.ToMarkdown();
}

}  // namespace

int RunTrpoBench(const TrpoBenchOptions& o, std::ostream& out, std::ostream& log) {
  // The shipped recipe (config/experts/hopper.yaml), checked at its checkpoints as
  // train-expert checks them.
  const rl::TrpoOptions options =
      LoadOptionsFile<rl::TrpoOptions>(FindDataFile("config/experts/hopper.yaml"), "trpo");
  Table curve({"env steps", "train min", "wall min", "batch return (stochastic)",
               "paper return, 5-episode check", "paper return, confirmed"});
  const double start = NowSeconds();
  double train_s = 0, minutes_to_row = -1, confirmed = std::nan(""), last_batch = std::nan("");
  auto wall_minutes = [&] { return (NowSeconds() - start) / 60; };
  rl::Trpo trpo(options);
  int64_t next_row = 0;
  while (wall_minutes() < o.max_minutes && trpo.env_steps() < trpo.options().total_env_steps) {
    const double t0 = NowSeconds();
    const rl::IterationStats s = trpo.Iterate();
    train_s += NowSeconds() - t0;
    if (s.episodes > 0) last_batch = s.mean_return;
    if (s.iteration % trpo.options().checkpoint_every != 0) continue;
    const double check = eval::SelectionReturn(trpo.policy(), trpo.options().env);
    std::string confirm = "-";
    if (check >= kPaperHopperRow) {
      const double c =
          eval::EvaluatePolicy(trpo.policy(), "hopper", sim::Protocol::kPaper, o.confirm_episodes, 0).mean;
      confirm = Format("%.1f", c);
      if (c >= kPaperHopperRow) confirmed = c;
    }
    log << Format("bench trpo: %lld steps, %.1f min, batch %.0f, check %.0f, confirmed %s\n",
                  static_cast<long long>(s.env_steps), wall_minutes(), last_batch, check, confirm.c_str());
    if (s.env_steps >= next_row || confirm != "-") {
      curve.AddRow({std::to_string(s.env_steps), Format("%.2f", train_s / 60), Format("%.2f", wall_minutes()),
                    Format("%.0f", last_batch), Format("%.0f", check), confirm});
      next_row += 500000;
    }
    if (!std::isnan(confirmed)) {
      minutes_to_row = wall_minutes();
      break;
    }
  }
  const int64_t steps = trpo.env_steps();
  const double sps = steps / train_s;
  out << "## TRPO on Hopper: the shipped recipe, timed (seed 0)\n\n"
      << "config/experts/hopper.yaml (paper protocol, from scratch). At every checkpoint the\n"
      << "5-episode paper-protocol check train-expert selects by; a check at the row is\n"
      << Format(
             "confirmed over %d episodes (seed 0, as the expert cards). Wall time includes the checks.\n\n",
             o.confirm_episodes)
      << curve.ToMarkdown() << "\n"
      << Format("Paper RL-expert row (paper protocol): %.0f; %s (%lld env steps, %.2f min of training).\n\n",
                kPaperHopperRow,
                minutes_to_row < 0 ? Format("not reached within %g min", o.max_minutes).c_str()
                                   : Format("reached after %.2f min of wall time: %.1f over %d episodes",
                                            minutes_to_row, confirmed, o.confirm_episodes)
                                         .c_str(),
                static_cast<long long>(steps), train_s / 60);
  if (o.gym_curve_steps > 0) {
    out << "## TRPO under gym's protocol next to OpenAI Baselines (seed 0)\n\n"
        << "config/bench/trpo_gym_1m.yaml for each robot. Batch return = the mean return of the training\n"
        << "episodes that ended in each quarter (stochastic policy), as Baselines' curves report it.\n\n"
        << GymCurves(o, log) << "\n";
  }
  out << Format("RESULT trpo_env_steps_per_s=%.0f hopper_minutes_to_paper_row=%.2f\n", sps, minutes_to_row);
  return 0;
}

}  // namespace copycat::bench
