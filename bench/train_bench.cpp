#include "train_bench.h"

#include <unistd.h>

#include <algorithm>
#include <thread>

#include "bench_util.h"
#include "copycat/common/paths.h"
#include "copycat/common/rng.h"
#include "copycat/common/table.h"
#include "copycat/eval/evaluate.h"
#include "copycat/eval/predictability.h"
#include "copycat/eval/probe.h"
#include "copycat/experiment/experiment.h"
#include "copycat/experiment/slurm.h"
#include "copycat/il/trainer.h"

namespace copycat::bench {
namespace {

data::DemoSet HopperSized() {
  data::DemoSet s;
  s.env.robot = "hopper";
  Rng rng(1);
  for (int e = 0; e < 20; ++e) {
    data::Episode ep;
    ep.positions.resize(5, 1001);
    ep.full.setZero(11, 1001);
    ep.actions.resize(3, 1001);
    ep.rewards.setZero(1001);
    for (Eigen::Index k = 0; k < ep.positions.size(); ++k) ep.positions.data()[k] = rng.Normal();
    for (Eigen::Index k = 0; k < ep.actions.size(); ++k) ep.actions.data()[k] = rng.Uniform(-1, 1);
    s.episodes.push_back(ep);
  }
  return s;
}

// `iterations` at the protocol's batch of 64; a method with a larger batch (palr: 1024) is
// measured on as many samples, so its few slow iterations do not take the bench's hour.
il::TrainOptions Options(const std::string& method, int64_t iterations, nn::Precision precision) {
  const int batch = il::ResolveTrainOptions(method, "", "hopper", 0).batch;
  const int64_t its = std::max<int64_t>(50, iterations * 64 / std::max(batch, 64));
  il::TrainOptions o = il::ResolveTrainOptions(method, "", "hopper", its);
  o.keep_from = its + 1;
  o.report_every = its;
  o.precision = precision;
  return o;
}

// The eight offline rows of the paper's Table 1 (the experiment grid's default methods),
// which the row estimate adds up.
bool InTable1(const std::string& m) {
  const std::vector<std::string> rows = experiment::ExperimentOptions().methods;
  return std::find(rows.begin(), rows.end(), m) != rows.end();
}

}  // namespace

int RunTrainBench(const TrainBenchOptions& b, std::ostream& out, std::ostream& log) {
  const data::DemoSet demos = HopperSized();
  const std::string dir = "/tmp/copycat_bench_train_" + std::to_string(::getpid());
  MakeDirs(dir);
  Table t({"method", "it/s, alone", "it/s, " + std::to_string(b.jobs) + " at once",
           "300k iterations (min, at once)"});
  double row_seconds = 0, fca = 0, bc = 0;
  experiment::TrainRates rates_table;
  for (const auto& m : il::MethodNames()) {
    log << "bench train: " << m << " ..." << std::endl;
    const il::TrainResult alone = il::Train(demos, Options(m, b.iterations, b.precision), dir + "/" + m + ".ckpt");
    std::vector<double> rates(b.jobs);
    std::vector<std::thread> threads;
    for (int j = 0; j < b.jobs; ++j) {
      threads.emplace_back([&, j] {
        rates[j] =
            il::Train(demos, Options(m, b.iterations, b.precision), dir + "/" + m + "_" + std::to_string(j) + ".ckpt")
                .iterations_per_s;
      });
    }
    for (auto& th : threads) th.join();
    const double together = Median(rates);
    rates_table.its_per_s[m] = together;
    const double minutes = 300000 / together / 60;
    if (InTable1(m)) row_seconds += 5 * 300000 / together;
    if (m == "fca") fca = alone.iterations_per_s;
    if (m == "bc_oh") bc = alone.iterations_per_s;
    t.AddRow({m, Format("%.0f", alone.iterations_per_s), Format("%.0f", together), Format("%.1f", minutes)});
  }
  // The per-cell work besides training (paper protocol, Hopper, the grid's settings).
  log << "bench train: per-cell evaluation overhead ..." << std::endl;
  const double e0 = NowSeconds();
  const std::string ckpt = dir + "/bc_oh.ckpt";
  const auto av =
      eval::EvaluateAveraged({ckpt, ckpt, ckpt, ckpt, ckpt}, sim::Protocol::kPaper, 10, 1000, 1, true);
  std::vector<Eigen::MatrixXd> actions;
  for (const auto& e : av.per_checkpoint.back().episodes) actions.push_back(e.actions);
  eval::ActionPredictabilityMse(actions, {});
  auto policy = il::Policy::Load(ckpt);
  nn::RegressorOptions ro;
  ro.epochs = 100;
  eval::ProbeAdversary(*policy, demos, 0.2, 0, ro);
  const double overhead = NowSeconds() - e0;
  row_seconds = (row_seconds + 8 * 5 * overhead) / b.jobs;
  out << Format(
             "Training on Hopper-sized data in %s, %lld iterations per measurement; a cell's evaluation "
             "overhead %.1f s (5 checkpoints x 10 episodes, predictability, probe).\n\n",
             EnumToString(b.precision).c_str(), static_cast<long long>(b.iterations), overhead)
      << t.ToMarkdown()
      << Format("\nOne full Table-1 row (8 methods x 5 seeds x 300k iterations, %d at once): %.2f hours\n",
                b.jobs, row_seconds / 3600);
  if (!b.rates_out.empty()) {
    WriteFileAtomic(
        b.rates_out,
        rates_table.ToYaml(Format(
            "Iterations/s of one training per core, %d at once, Hopper-sized data: copycat bench train.\n"
            "overhead_seconds is kept at the shipped default: this bench's Hopper overhead is %.1f s, "
            "Humanoid's is larger.",
            b.jobs, overhead)),
        "train rates");
    log << "bench train: rates written to " << b.rates_out << std::endl;
  }
  out << Format("RESULT table1_row_hours=%.2f fca_its_per_s=%.0f bc_oh_its_per_s=%.0f precision=%s\n",
                row_seconds / 3600, fca, bc, EnumToString(b.precision).c_str());
  return 0;
}

}  // namespace copycat::bench
