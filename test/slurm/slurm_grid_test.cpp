// The experiment grid on a real single-node Slurm (scripts/slurm_local.sh) and in shards:
// a job array gives the same results as a local run, a cancelled task is resubmitted and its
// stale claim taken over, and shards that share --out run every cell exactly once. The tiny
// grid is test/slurm/tiny_grid.yaml (Hopper, bc_oh + fca, seeds 0-1, 300 iterations).
// Needs root (slurmd starts the jobs); if Slurm cannot start, the suite fails with the reason.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "copycat/experiment/claim.h"

namespace {

const std::string kRoot = COPYCAT_SOURCE_DIR;
const std::string kGrid = kRoot + "/test/slurm/tiny_grid.yaml";

std::string ShellQuote(const std::string& a) {
  std::string q = "'";
  for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool Exists(const std::string& path) { return std::ifstream(path).good(); }

struct CmdRun {
  int code = -1;
  std::string out, err;
};

// Everything of this run (the cluster, the grids, the commands' output) lives under one
// directory, removed at the end when every test passed.
const std::string& Base() {
  static const std::string base = ::testing::TempDir() + "/copycat_slurm_test_" + std::to_string(::getpid());
  return base;
}

// `command` through the test's own shell, stdout and stderr kept apart.
CmdRun Shell(const std::string& command, const std::string& tag) {
  const std::string base = Base() + "/cmd_" + tag;
  const int status =
      std::system((command + " >" + ShellQuote(base + ".out") + " 2>" + ShellQuote(base + ".err")).c_str());
  CmdRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadAll(base + ".out");
  r.err = ReadAll(base + ".err");
  return r;
}

CmdRun Copycat(const std::string& args, const std::string& tag) {
  return Shell(std::string(COPYCAT_CLI) + " " + args, tag);
}

std::string Experiment(const std::string& out) {
  return "experiment --config " + ShellQuote(kGrid) + " --out " + ShellQuote(out) + " --no-plot";
}

// results.csv as rows of column -> value, without the columns that time the run.
std::vector<std::map<std::string, std::string>> DeterministicCsv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::map<std::string, std::string>> rows;
  std::vector<std::string> header;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
    if (line.back() == ',') fields.push_back("");
    if (header.empty()) {
      header = fields;
      continue;
    }
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < fields.size(); ++i) {
      if (header[i] == "train_iterations_per_s" || header[i] == "train_seconds" ||
          header[i] == "cell_seconds") {
        continue;
      }
      row[header[i]] = fields[i];
    }
    rows.push_back(row);
  }
  return rows;
}

// Two free TCP ports in a row, for slurmctld and slurmd.
int FreePortPair() {
  for (int attempt = 0; attempt < 50; ++attempt) {
    int s = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_ANY);
    a.sin_port = 0;
    socklen_t len = sizeof(a);
    ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof(a));
    ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
    const int port = ntohs(a.sin_port);
    ::close(s);
    if (port < 1024 || port > 65000) continue;
    int t = ::socket(AF_INET, SOCK_STREAM, 0);
    a.sin_port = htons(static_cast<uint16_t>(port + 1));
    const bool free_next = ::bind(t, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0;
    ::close(t);
    if (free_next) return port;
  }
  return 16817;
}

class SlurmGrid : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::system(("mkdir -p " + ShellQuote(Base())).c_str());
    dir_ = new std::string(Base() + "/cluster");
    ::setenv("COPYCAT_SLURM_DIR", dir_->c_str(), 1);
    ::setenv("COPYCAT_SLURM_PORT", std::to_string(FreePortPair()).c_str(), 1);
    ::setenv("SLURM_CONF", (*dir_ + "/slurm.conf").c_str(), 1);
    const CmdRun r = Shell("bash " + ShellQuote(kRoot + "/scripts/slurm_local.sh") + " start", "start");
    start_error_ = new std::string(r.code == 0 ? "" : "scripts/slurm_local.sh start failed: " + r.err);
    // The reference: the same grid run locally, two cells at once.
    reference_ = new std::string(Base() + "/reference");
    const CmdRun local = Copycat(Experiment(*reference_) + " --jobs 2", "reference");
    if (local.code != 0) *start_error_ += "the local reference run failed: " + local.err;
  }
  static void TearDownTestSuite() {
    const CmdRun r = Shell("bash " + ShellQuote(kRoot + "/scripts/slurm_local.sh") + " stop", "stop");
    EXPECT_EQ(r.code, 0) << r.err;
    // Nothing left running: no pid file of the daemons, no slurmstepd of this cluster.
    EXPECT_FALSE(Exists(*dir_ + "/run/slurmctld.pid"));
    EXPECT_FALSE(Exists(*dir_ + "/run/slurmd.pid"));
    EXPECT_FALSE(Exists(*dir_ + "/munge/munged.pid"));
    if (::testing::UnitTest::GetInstance()->Passed()) {
      std::system(("rm -rf " + ShellQuote(Base())).c_str());
    } else {
      std::cerr << "slurm_tests: kept " << Base() << " (the cluster's logs are in cluster/log)\n";
    }
  }
  void SetUp() override { ASSERT_TRUE(start_error_->empty()) << *start_error_; }

  static std::string* dir_;
  static std::string* start_error_;
  static std::string* reference_;
};
std::string* SlurmGrid::dir_ = nullptr;
std::string* SlurmGrid::start_error_ = nullptr;
std::string* SlurmGrid::reference_ = nullptr;

std::string Out(const std::string& name) { return Base() + "/" + name; }

TEST_F(SlurmGrid, AJobArrayGivesTheLocalRunsResults) {
  const std::string out = Out("array");
  const CmdRun r = Copycat(Experiment(out) + " --launcher slurm --wait --poll 1 --max-parallel 2", "array");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("array job "), std::string::npos) << r.out;  // the job id is printed
  EXPECT_NE(r.out.find("prepare job "), std::string::npos) << r.out;
  const std::string script = ReadAll(out + "/slurm/array.sbatch");
  EXPECT_NE(script.find("#SBATCH --array=0-3%2\n"), std::string::npos) << script;
  EXPECT_NE(script.find("#SBATCH --cpus-per-task=1\n"), std::string::npos) << script;
  EXPECT_NE(script.find("--cell \"$cell\""), std::string::npos) << script;
  const auto reference = DeterministicCsv(*reference_ + "/results.csv");
  ASSERT_EQ(reference.size(), 4u);
  EXPECT_EQ(DeterministicCsv(out + "/results.csv"), reference);
  // Every cell ran in its own array task, each claimed by its Slurm job.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("array job (\\d+)"))) << r.out;
  int logs = 0;
  for (int t = 0; t < 4; ++t) {
    const std::string log =
        ReadAll(out + "/slurm/logs/cell_" + std::string(m[1]) + "_" + std::to_string(t) + ".log");
    logs += log.find("1 cells run") != std::string::npos;
  }
  EXPECT_EQ(logs, 4);
  // Nothing left to submit: a second launch says so and submits nothing.
  const CmdRun again = Copycat(Experiment(out) + " --launcher slurm", "array_again");
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.err.find("nothing to submit"), std::string::npos) << again.err;
}

TEST_F(SlurmGrid, ACancelledTaskIsResubmittedAndItsStaleClaimTakenOver) {
  const std::string out = Out("cancel");
  const CmdRun submitted = Copycat(Experiment(out) + " --launcher slurm", "cancel_submit");
  ASSERT_EQ(submitted.code, 0) << submitted.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(submitted.out, m, std::regex("array job (\\d+)"))) << submitted.out;
  const std::string job = m[1];
  // Task 0 runs cell 0: freeze it once it has claimed the cell, so that the cancel lands
  // mid-cell whatever the machine's speed, then cancel that one task.
  const std::string claim = out + "/hopper/bc_oh/seed0/claim.lock";
  copycat::experiment::ClaimHolder holder;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (!copycat::experiment::ReadClaim(claim, &holder) || !holder.readable) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "cell 0 was never claimed";
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_NE(holder.label.find("slurm job " + job + "_0"), std::string::npos) << holder.label;
  ASSERT_EQ(::kill(static_cast<pid_t>(holder.pid), SIGSTOP), 0);
  EXPECT_FALSE(Exists(out + "/hopper/bc_oh/seed0/result.json"));
  const CmdRun cancel = Shell("scancel " + job + "_0", "scancel");
  ASSERT_EQ(cancel.code, 0) << cancel.err;
  // The rest of the array finishes; the cancelled cell is left with a dead holder's claim.
  for (;;) {
    const CmdRun q = Shell("squeue -h -j " + job, "squeue");
    if (q.out.find_first_not_of(" \n") == std::string::npos) break;
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << q.out;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  EXPECT_FALSE(Exists(out + "/hopper/bc_oh/seed0/result.json"));
  EXPECT_TRUE(Exists(out + "/hopper/fca/seed1/result.json"));
  const CmdRun status = Copycat(Experiment(out) + " --status", "cancel_status");
  EXPECT_NE(status.out.find("3 finished, 0 running, 0 failed, 1 left"), std::string::npos) << status.out;
  const CmdRun list = Copycat(Experiment(out) + " --list", "cancel_list");
  EXPECT_NE(list.out.find("left: stale claim: host"), std::string::npos) << list.out;

  // Re-running submits only the unfinished cell; its task takes the claim over.
  const CmdRun again = Copycat(Experiment(out) + " --launcher slurm --wait --poll 1", "cancel_again");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.err.find("1 cells as one Slurm array"), std::string::npos) << again.err;
  EXPECT_EQ(again.out.find("prepare job"), std::string::npos) << again.out;  // prepared already
  ASSERT_TRUE(std::regex_search(again.out, m, std::regex("array job (\\d+)"))) << again.out;
  const std::string log = ReadAll(out + "/slurm/logs/cell_" + std::string(m[1]) + "_0.log");
  EXPECT_NE(log.find("hopper bc_oh seed 0 [0]: took over a stale claim (host"), std::string::npos) << log;
  EXPECT_EQ(DeterministicCsv(out + "/results.csv"), DeterministicCsv(*reference_ + "/results.csv"));
}

TEST_F(SlurmGrid, ShardsAndALocalRunSharingOneOutRunEveryCellOnce) {
  const std::string out = Out("shards");
  std::vector<CmdRun> runs(3);
  std::vector<std::thread> threads;
  const std::vector<std::string> extra = {" --shard 0/2 --jobs 1", " --shard 1/2 --jobs 1", " --jobs 1"};
  for (size_t i = 0; i < 3; ++i) {
    threads.emplace_back(
        [&, i] { runs[i] = Copycat(Experiment(out) + extra[i], "shard" + std::to_string(i)); });
  }
  for (auto& t : threads) t.join();
  std::map<std::string, int> ran;
  int recorded = 0;
  const std::regex cell_line("experiment: (hopper \\w+ seed \\d) \\[\\d\\]: return");
  for (const auto& r : runs) {
    EXPECT_EQ(r.code, 0) << r.err;
    for (auto it = std::sregex_iterator(r.err.begin(), r.err.end(), cell_line); it != std::sregex_iterator();
         ++it) {
      ++ran[(*it)[1]];
    }
    for (size_t at = r.err.find("experiment: recording"); at != std::string::npos;
         at = r.err.find("experiment: recording", at + 1)) {
      ++recorded;
    }
  }
  EXPECT_EQ(ran.size(), 4u);
  for (const auto& [cell, times] : ran) EXPECT_EQ(times, 1) << cell;
  EXPECT_EQ(recorded, 1);  // the demonstrations too: one process records, the others wait for it
  EXPECT_EQ(DeterministicCsv(out + "/results.csv"), DeterministicCsv(*reference_ + "/results.csv"));
  // The cell and shard selections refuse what does not exist.
  EXPECT_NE(Copycat(Experiment(out) + " --cell 4", "cell4").code, 0);
  EXPECT_NE(Copycat(Experiment(out) + " --shard 2/2", "shard22").code, 0);
  EXPECT_NE(Copycat(Experiment(out) + " --shard 1", "shard1").code, 0);
  const CmdRun one = Copycat(Experiment(out) + " --cell 3", "cell3");
  EXPECT_EQ(one.code, 0) << one.err;
  EXPECT_NE(one.err.find("0 cells run, 1 already finished"), std::string::npos) << one.err;
}

TEST_F(SlurmGrid, DryRunWritesTheScriptsAndSubmitsNothing) {
  const std::string out = Out("dry");
  const CmdRun r = Copycat(Experiment(out) +
                               " --launcher slurm --dry-run --partition short --account lab --mem 2G"
                               " --sbatch-arg=--qos=normal --sbatch-arg=--nice=10 --time-per-cell 45",
                           "dry");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string script = ReadAll(out + "/slurm/array.sbatch");
  for (const char* line : {"#SBATCH --partition=short\n", "#SBATCH --account=lab\n", "#SBATCH --mem=2G\n",
                           "#SBATCH --qos=normal\n", "#SBATCH --nice=10\n", "#SBATCH --time=0-00:45:00\n",
                           "#SBATCH --array=0-3\n", "cells=(0 1 2 3)\n"}) {
    EXPECT_NE(script.find(line), std::string::npos) << line << " in\n" << script;
  }
  EXPECT_TRUE(Exists(out + "/slurm/prepare.sbatch"));
  EXPECT_NE(ReadAll(out + "/slurm/cells.tsv").find("3\t3\thopper\tfca\t1\n"), std::string::npos);
  EXPECT_NE(r.out.find("--dependency=afterok:$PREPARE"), std::string::npos) << r.out;
  EXPECT_FALSE(Exists(out + "/hopper/expert.json"));  // nothing ran
  const CmdRun q = Shell("squeue -h -n copycat-grid", "dry_squeue");
  EXPECT_EQ(q.out.find_first_not_of(" \n"), std::string::npos) << q.out;
  // An argument that would inject a line into the script is refused.
  const CmdRun bad =
      Copycat(Experiment(out) + " --launcher slurm --dry-run --partition \"$(printf 'a\\nb')\"", "dry_bad");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.err.find("line break"), std::string::npos) << bad.err;
}

}  // namespace
