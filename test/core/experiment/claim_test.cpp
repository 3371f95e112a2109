// Claims on a unit of work (experiment/claim.h): one holder at a time, a dead or silent
// holder's claim taken over, a live one left alone, the heartbeat, the grid's own use.
#include "copycat/experiment/claim.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <thread>

#include "copycat/common/check.h"
#include "copycat/common/paths.h"
#include "copycat/experiment/experiment.h"

namespace copycat::experiment {
namespace {

std::string TempDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/copycat_claim_" + name + "_" + std::to_string(::getpid());
  std::system(("rm -rf '" + dir + "'").c_str());
  MakeDirs(dir);
  return dir;
}

void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// Sets the file's modification time `seconds` into the past.
void Age(const std::string& path, double seconds) {
  timespec times[2];
  ::clock_gettime(CLOCK_REALTIME, &times[0]);
  times[0].tv_sec -= static_cast<time_t>(seconds);
  times[1] = times[0];
  ASSERT_EQ(::utimensat(AT_FDCWD, path.c_str(), times, 0), 0);
}

TEST(Claim, OneHolderAtATimeAndReleasedOnDestruction) {
  const std::string path = TempDir("one") + "/claim.lock";
  auto first = ClaimLock::TryAcquire(path, 900, "first");
  ASSERT_NE(first, nullptr);
  ClaimHolder holder;
  ASSERT_TRUE(ReadClaim(path, &holder));
  EXPECT_TRUE(holder.readable);
  EXPECT_EQ(holder.host, HostName());
  EXPECT_EQ(holder.pid, ::getpid());
  EXPECT_EQ(holder.label, "first");
  EXPECT_FALSE(IsStale(holder, 900));
  ClaimHolder seen;
  std::string took_over;
  EXPECT_EQ(ClaimLock::TryAcquire(path, 900, "second", &seen, &took_over), nullptr);  // a live holder
  EXPECT_EQ(seen.label, "first");
  EXPECT_TRUE(took_over.empty());
  first.reset();
  EXPECT_FALSE(FileExists(path));
  EXPECT_NE(ClaimLock::TryAcquire(path, 900, "second"), nullptr);
  EXPECT_THROW(ClaimLock::TryAcquire(path, 0), InvalidArgument);
}

TEST(Claim, ADeadHoldersClaimOnThisHostIsTakenOver) {
  const std::string path = TempDir("dead") + "/claim.lock";
  const pid_t child = ::fork();
  if (child == 0) {
    // Claims and dies without releasing (as a killed process does).
    auto claim = ClaimLock::TryAcquire(path, 900, "child");
    ::_exit(claim ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  ClaimHolder holder;
  ASSERT_TRUE(ReadClaim(path, &holder));
  EXPECT_EQ(holder.pid, child);
  EXPECT_TRUE(IsStale(holder, 900));  // same host, pid gone
  std::string took_over;
  auto claim = ClaimLock::TryAcquire(path, 900, "heir", nullptr, &took_over);
  ASSERT_NE(claim, nullptr);
  EXPECT_NE(took_over.find("pid " + std::to_string(child) + " (child)"), std::string::npos) << took_over;
  ASSERT_TRUE(ReadClaim(path, &holder));
  EXPECT_EQ(holder.label, "heir");
}

TEST(Claim, AnotherHostsClaimIsStaleOnlyAfterItsHeartbeatTimesOut) {
  const std::string dir = TempDir("host");
  const std::string path = dir + "/claim.lock";
  Write(path, "host=elsewhere-node-17\npid=1\nstarted=1700000000\nlabel=slurm job 5_2\n");
  ClaimHolder holder;
  EXPECT_EQ(ClaimLock::TryAcquire(path, 60, "", &holder), nullptr);  // fresh: its pid cannot be checked here
  EXPECT_EQ(holder.host, "elsewhere-node-17");
  Age(path, 120);
  std::string took_over;
  auto claim = ClaimLock::TryAcquire(path, 60, "", nullptr, &took_over);
  ASSERT_NE(claim, nullptr);
  EXPECT_NE(took_over.find("host elsewhere-node-17 pid 1 (slurm job 5_2)"), std::string::npos) << took_over;
  // An unreadable lock file is judged by its age alone.
  const std::string junk = dir + "/junk.lock";
  Write(junk, "garbage without keys\n");
  EXPECT_EQ(ClaimLock::TryAcquire(junk, 60), nullptr);
  Age(junk, 120);
  EXPECT_NE(ClaimLock::TryAcquire(junk, 60), nullptr);
  // A half-finished take-over's guard older than a minute does not block forever.
  const std::string guarded = dir + "/guarded.lock";
  Write(guarded, "host=elsewhere\npid=1\nstarted=1\n");
  Age(guarded, 120);
  Write(guarded + ".takeover", "x");
  EXPECT_EQ(ClaimLock::TryAcquire(guarded, 60), nullptr);  // someone is taking it over right now
  Age(guarded + ".takeover", 120);
  EXPECT_NE(ClaimLock::TryAcquire(guarded, 60), nullptr);
}

TEST(Claim, TheHeartbeatKeepsALongHeldClaimFresh) {
  const std::string path = TempDir("beat") + "/claim.lock";
  auto claim = ClaimLock::TryAcquire(path, 1.0);  // heartbeat every 0.1 s
  ASSERT_NE(claim, nullptr);
  Age(path, 30);
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  ClaimHolder holder;
  ASSERT_TRUE(ReadClaim(path, &holder));
  EXPECT_LT(holder.heartbeat_age, 1.0);
  EXPECT_FALSE(IsStale(holder, 1.0));
}

TEST(Claim, ManyThreadsRacingForOneClaimGetItOnce) {
  const std::string path = TempDir("race") + "/claim.lock";
  Write(path, "host=elsewhere\npid=1\nstarted=1\n");
  Age(path, 120);  // stale: every thread tries to take it over at once
  std::atomic<int> won{0};
  std::vector<std::unique_ptr<ClaimLock>> held(8);
  std::vector<std::thread> threads;
  for (int i = 0; i < 8; ++i) {
    threads.emplace_back([&, i] {
      held[i] = ClaimLock::TryAcquire(path, 60, "t" + std::to_string(i));
      if (held[i]) ++won;
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(won.load(), 1);
}

TEST(Claim, TheGridTakesOverAStaleCellClaimAndReportsStates) {
  const std::string out = TempDir("grid");
  ExperimentOptions o;
  o.source = "smooth";
  o.robots = {"hopper"};
  o.methods = {"bc_oh"};
  o.seeds = {0, 1, 2};
  const auto cells = GridCells(o, out);
  ASSERT_EQ(cells.size(), 3u);
  EXPECT_EQ(cells[2].index, 2);
  EXPECT_EQ(cells[2].dir, out + "/hopper/bc_oh/seed2");
  MakeDirs(cells[0].dir);
  MakeDirs(cells[1].dir);
  Write(cells[0].dir + "/failed.txt", "host vm pid 1 at 0\nexperiment: something broke\n");
  auto running = ClaimLock::TryAcquire(cells[1].dir + "/claim.lock", 900, "here");
  ASSERT_NE(running, nullptr);
  const auto status = GridStatus(o, out);
  EXPECT_EQ(status[0].state, CellState::kFailed);
  EXPECT_EQ(status[0].detail, "experiment: something broke");
  EXPECT_EQ(status[1].state, CellState::kRunning);
  EXPECT_NE(status[1].detail.find("(here)"), std::string::npos);
  EXPECT_EQ(status[2].state, CellState::kLeft);
  const std::string text = GridStatusText(status);
  EXPECT_NE(text.find("3 cells: 0 finished, 1 running, 1 failed, 1 left"), std::string::npos) << text;
  EXPECT_NE(text.find("ETA: unknown"), std::string::npos) << text;
  EXPECT_NE(text.find("| finished | hopper |"), std::string::npos) << text;
  EXPECT_NE(text.find("| bc_oh    | 0/3    |"), std::string::npos) << text;
  EXPECT_NE(GridListText(status).find("   2  hopper        bc_oh             seed 2   left"),
            std::string::npos)
      << GridListText(status);
}

// The ETA's estimate per cell: the pair's own mean, else the method's mean elsewhere scaled by
// how slow the robot's cells were, else the mean of all.
TEST(Claim, EstimatesACellFromItsRobotAndMethod) {
  std::vector<CellStatus> status;
  const auto add = [&](const std::string& robot, const std::string& method, CellState state, double seconds) {
    CellStatus s;
    s.cell.robot = robot;
    s.cell.method = method;
    s.state = state;
    s.result.cell_seconds = seconds;
    status.push_back(s);
  };
  EXPECT_EQ(EstimatedCellSeconds(status, "hopper", "bc_oh"), 0.0);
  add("hopper", "bc_oh", CellState::kFinished, 100);
  add("hopper", "bc_oh", CellState::kFinished, 120);
  add("hopper", "fca", CellState::kFinished, 200);
  add("walker2d", "bc_oh", CellState::kFinished, 330);
  add("walker2d", "fca", CellState::kLeft, 0);
  add("ant", "bc_oh_rnn", CellState::kLeft, 0);
  EXPECT_DOUBLE_EQ(EstimatedCellSeconds(status, "hopper", "bc_oh"), 110);
  EXPECT_DOUBLE_EQ(EstimatedCellSeconds(status, "walker2d", "bc_oh"), 330);
  // Walker2d's cells take 330 / 110 = 3 times Hopper's.
  EXPECT_NEAR(EstimatedCellSeconds(status, "walker2d", "fca"), 600, 1e-9);
  // Hopper's factor against Walker2d: 110 / 330.
  add("walker2d", "dropout_bc", CellState::kFinished, 90);
  EXPECT_NEAR(EstimatedCellSeconds(status, "hopper", "dropout_bc"), 30, 1e-9);
  // A robot with no finished cell: the method's mean; a method with none: the mean of all.
  EXPECT_DOUBLE_EQ(EstimatedCellSeconds(status, "ant", "fca"), 200);
  EXPECT_DOUBLE_EQ(EstimatedCellSeconds(status, "ant", "bc_oh_rnn"), (100 + 120 + 200 + 330 + 90) / 5.0);
  // Unfinished cells, nothing running: walker2d fca 600 s + ant rnn 168 s.
  const std::string text = GridStatusText(status);
  EXPECT_NE(text.find("ETA: 0.2 h for the 2 unfinished cells at 1 at once"), std::string::npos) << text;
  // bc_oh_rnn has no finished cell anywhere: its estimate is said to be a guess; fca's is not.
  EXPECT_NE(text.find("a guess for 1 of them: no cell of bc_oh_rnn has finished"), std::string::npos) << text;
  add("ant", "bc_oh_rnn", CellState::kLeft, 0);
  add("ant", "keyframe", CellState::kLeft, 0);
  EXPECT_NE(GridStatusText(status).find("a guess for 3 of them: no cell of bc_oh_rnn, keyframe has finished"),
            std::string::npos)
      << GridStatusText(status);
  add("ant", "bc_oh_rnn", CellState::kFinished, 50);
  add("ant", "keyframe", CellState::kFinished, 50);
  EXPECT_EQ(GridStatusText(status).find("a guess"), std::string::npos) << GridStatusText(status);
  // Finished over all, per method and robot; "-" where the grid has no such cell.
  EXPECT_NE(text.find("| finished   | hopper | walker2d | ant |"), std::string::npos) << text;
  EXPECT_NE(text.find("| bc_oh      | 2/2    | 1/1      | -   |"), std::string::npos) << text;
  EXPECT_NE(text.find("| fca        | 1/1    | 0/1      | -   |"), std::string::npos) << text;
  EXPECT_NE(text.find("| bc_oh_rnn  | -      | -        | 0/1 |"), std::string::npos) << text;
}

TEST(Claim, ShardsAndCellsSelectByIndex) {
  EXPECT_EQ(ParseShard("1/3").shard, 1);
  EXPECT_EQ(ParseShard("1/3").shards, 3);
  EXPECT_TRUE(ParseShard("1/3").Selects(4));
  EXPECT_FALSE(ParseShard("1/3").Selects(5));
  for (const char* bad : {"3/3", "1", "/2", "a/2", "1/0", "-1/2", "1/2/3"}) {
    EXPECT_THROW(ParseShard(bad), InvalidArgument) << bad;
  }
  CellSelection one;
  one.cell = 7;
  EXPECT_TRUE(one.Selects(7));
  EXPECT_FALSE(one.Selects(0));
  EXPECT_THROW(one.Validate(7), InvalidArgument);
  EXPECT_NO_THROW(one.Validate(8));
}

}  // namespace
}  // namespace copycat::experiment
