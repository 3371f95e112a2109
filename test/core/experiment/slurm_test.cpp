// The Slurm job array's plan (experiment/slurm.h): time limits from measured rates, the
// scripts' directives and cell table, refused arguments.
#include "copycat/experiment/slurm.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "copycat/common/check.h"
#include "copycat/common/paths.h"

namespace copycat::experiment {
namespace {

ExperimentOptions Tiny() {
  ExperimentOptions o;
  o.source = "smooth";
  o.robots = {"hopper"};
  o.methods = {"bc_oh", "fca"};
  o.seeds = {0, 1};
  o.iterations = 30000;
  return o;
}

std::vector<CellStatus> Fresh(const ExperimentOptions& o, const std::string& out) {
  std::vector<CellStatus> status;
  for (const auto& c : GridCells(o, out)) {
    CellStatus s;
    s.cell = c;
    status.push_back(s);
  }
  return status;
}

TrainRates Rates() {
  TrainRates r;
  r.its_per_s = {{"bc_oh", 1000}, {"fca", 500}};
  r.overhead_seconds = 60;
  return r;
}

TEST(Slurm, TimeLimitsAndQuoting) {
  EXPECT_EQ(SlurmTimeLimit(16), "0-00:16:00");
  EXPECT_EQ(SlurmTimeLimit(90.2), "0-01:31:00");
  EXPECT_EQ(SlurmTimeLimit(1441), "1-00:01:00");
  EXPECT_THROW(SlurmTimeLimit(0), InvalidArgument);
  EXPECT_EQ(ParseSbatchJobId("123\n"), "123");
  EXPECT_EQ(ParseSbatchJobId("77;cluster\n"), "77");
  EXPECT_THROW(ParseSbatchJobId("sbatch: error\n"), InvalidArgument);
}

TEST(Slurm, EstimatesFromTheGridsOwnCellsFirstThenTheRates) {
  const ExperimentOptions o = Tiny();
  auto status = Fresh(o, "/x");
  // No finished cell: the rates file (fca 500 it/s: 60 s + 60 s overhead = 2 min).
  EXPECT_NEAR(EstimateCellMinutes(o, status[2].cell, status, Rates()), 2.0, 1e-9);
  // A method missing from the table takes its slowest rate.
  TrainRates only_fast;
  only_fast.its_per_s = {{"bc_oh", 3000}, {"bc_so", 1500}};
  only_fast.overhead_seconds = 0;
  EXPECT_NEAR(EstimateCellMinutes(o, status[2].cell, status, only_fast), 30000.0 / 1500 / 60, 1e-9);
  // A finished fca cell of the grid: its measured rate and time besides training win.
  status[3].state = CellState::kFinished;
  status[3].result.train_iterations_per_s = 250;
  status[3].result.train_seconds = 120;
  status[3].result.cell_seconds = 150;
  EXPECT_NEAR(EstimateCellMinutes(o, status[2].cell, status, Rates()), (120.0 + 30) / 60, 1e-9);
}

TEST(Slurm, ThePlanSubmitsTheUnfinishedCellsWithTheirDirectives) {
  const std::string out = ::testing::TempDir() + "/copycat_slurm_plan_" + std::to_string(::getpid());
  MakeDirs(out + "/hopper");
  const ExperimentOptions o = Tiny();
  auto status = Fresh(o, out);
  status[0].state = CellState::kFinished;
  status[1].state = CellState::kRunning;
  status[2].state = CellState::kFailed;  // retried
  SlurmOptions s;
  s.copycat = "/opt/copycat/bin/copycat";
  s.config = out + "/slurm/experiment.yaml";
  s.out = out;
  s.max_parallel = 3;
  s.partition = "short";
  s.extra = {"--qos=low"};
  const SlurmPlan plan = PlanSlurm(o, status, s, Rates());
  ASSERT_EQ(plan.cells.size(), 2u);
  EXPECT_EQ(plan.cells[0].index, 2);
  EXPECT_EQ(plan.cells[1].index, 3);
  EXPECT_TRUE(plan.prepare);                      // no hopper/expert.json yet
  EXPECT_DOUBLE_EQ(plan.minutes_per_task, 10.0);  // 2 min x 3 = 6, at least 10
  for (const char* line :
       {"#SBATCH --array=0-1%3\n", "#SBATCH --cpus-per-task=1\n", "#SBATCH --time=0-00:10:00\n",
        "#SBATCH --partition=short\n", "#SBATCH --qos=low\n", "cells=(2 3)\n"}) {
    EXPECT_NE(plan.array_script.find(line), std::string::npos) << line << plan.array_script;
  }
  EXPECT_NE(plan.array_script.find("exec '/opt/copycat/bin/copycat' experiment --config '" + s.config +
                                   "' --out '" + out + "' --no-plot --cell \"$cell\"\n"),
            std::string::npos)
      << plan.array_script;
  EXPECT_NE(plan.prepare_script.find(" --prepare\n"), std::string::npos);
  EXPECT_EQ(plan.cells_table,
            "task\tcell\trobot\tmethod\tseed\n0\t2\thopper\tfca\t0\n1\t3\thopper\tfca\t1\n");
  std::ofstream(out + "/hopper/expert.json") << "{}";
  EXPECT_FALSE(PlanSlurm(o, status, s, Rates()).prepare);
  // A reference with fewer measurements than expert_repeats asks for is prepared again.
  ExpertReference e;
  e.robot = "hopper";
  std::ofstream(out + "/hopper/expert.json") << ToJson(e);
  ExperimentOptions repeated = o;
  repeated.expert_repeats = 3;
  EXPECT_TRUE(PlanSlurm(repeated, status, s, Rates()).prepare);
  e.action_predictability_equal_repeats = {1, 2, 3};
  std::ofstream(out + "/hopper/expert.json") << ToJson(e);
  EXPECT_FALSE(PlanSlurm(repeated, status, s, Rates()).prepare);

  SlurmOptions bad = s;
  bad.account = "a\nb";
  EXPECT_THROW(PlanSlurm(o, status, bad, Rates()), InvalidArgument);
  bad = s;
  bad.extra = {"qos=low"};
  EXPECT_THROW(PlanSlurm(o, status, bad, Rates()), InvalidArgument);
  bad = s;
  bad.out = "relative/dir";
  EXPECT_THROW(PlanSlurm(o, status, bad, Rates()), InvalidArgument);
  for (auto& st : status) st.state = CellState::kFinished;
  EXPECT_THROW(PlanSlurm(o, status, s, Rates()), InvalidArgument);  // nothing to submit
  std::system(("rm -rf '" + out + "'").c_str());
}

TEST(Slurm, TheShippedRatesLoadAndBadOnesAreNamed) {
  const TrainRates r = TrainRates::Load(FindDataFile("config/cluster/train_rates.yaml"));
  EXPECT_GT(r.its_per_s.at("fca"), 0);
  EXPECT_GT(r.overhead_seconds, 0);
  const std::string path = ::testing::TempDir() + "/copycat_rates_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(path) << "train_rates: {its_per_s: {fca: -3}}\n";
  EXPECT_THROW(TrainRates::Load(path), InvalidArgument);
  std::ofstream(path) << "train_rates: {its_per_s: {fca: 3}, speed: 2}\n";
  EXPECT_THROW(TrainRates::Load(path), InvalidArgument);
  const TrainRates back = [&] {
    std::ofstream(path) << r.ToYaml("a comment\nover two lines");
    return TrainRates::Load(path);
  }();
  EXPECT_EQ(back.its_per_s.size(), r.its_per_s.size());
}

}  // namespace
}  // namespace copycat::experiment
