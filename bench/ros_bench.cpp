#include "ros_bench.h"

#include <ros/ros.h>
#include <signal.h>
#include <std_srvs/SetBool.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <vector>

#include "bench_util.h"
#include "copycat/common/check.h"
#include "copycat/common/paths.h"
#include "copycat/common/table.h"
#include "copycat/il/policy.h"
#include "copycat/il/trainer.h"
#include "copycat/sim/env.h"
#include "copycat_imitation/SimStatus.h"

namespace copycat::bench {
namespace {

// A paper-size BC-OH policy for Hopper (random weights: the cost is the same).
std::string MakeBenchPolicy() {
  il::PolicyInfo info;
  info.method = "bc_oh";
  info.robot = "hopper";
  info.obs_dim = 5;
  info.act_dim = 3;
  il::FcaOptions fo;
  il::ApplyMethod("bc_oh", &fo);
  il::Policy p(info, fo, 0);
  const std::string path = "/tmp/copycat_bench_ros_policy_" + std::to_string(::getpid()) + ".ckpt";
  p.Save(path);
  return path;
}

// The same loop in-process: observe, window, act, step.
double InProcessStepsPerSecond(const std::string& policy_path, double seconds) {
  auto policy = il::Policy::Load(policy_path);
  sim::EnvOptions eo;
  eo.robot = "hopper";
  eo.clip_actions = true;
  sim::Env env(eo);
  il::HistoryWindow window(2, 5);
  std::vector<double> obs(5), act(3);
  uint64_t steps = 0, episode = 0;
  env.Reset(MixSeed(0, episode));
  env.Observe(sim::ObsMode::kPositions, obs.data());
  window.Reset(obs.data());
  const double start = NowSeconds();
  while (NowSeconds() - start < seconds) {
    for (int k = 0; k < 100; ++k) {
      const nn::Mat& a = policy->Act(window.window());
      for (int i = 0; i < 3; ++i) act[i] = a(i, 0);
      ++steps;
      if (env.Step(act).done()) {
        env.Reset(MixSeed(0, ++episode));
        env.Observe(sim::ObsMode::kPositions, obs.data());
        window.Reset(obs.data());
      } else {
        env.Observe(sim::ObsMode::kPositions, obs.data());
        window.Push(obs.data());
      }
    }
  }
  return steps / (NowSeconds() - start);
}

struct LoopResult {
  std::string name;
  bool realtime = false, in_process = false;
  double steps_per_s = 0;
  copycat_imitation::SimStatus status;  // at the end (counters since the loop started)
  uint64_t missed = 0, overruns = 0;    // during the measured window
};

// Unpauses <ns>/sim, lets it warm up, measures for `seconds`, pauses it again.
LoopResult MeasureLoop(ros::NodeHandle& nh, const std::string& ns, bool realtime, bool in_process,
                       double seconds, std::ostream& log) {
  LoopResult r;
  r.name = ns;
  r.realtime = realtime;
  r.in_process = in_process;
  std::mutex m;
  std::vector<std::pair<double, copycat_imitation::SimStatus>> samples;
  ros::Subscriber sub = nh.subscribe<copycat_imitation::SimStatus>(
      ns + "/sim/status", 100, [&](const copycat_imitation::SimStatus::ConstPtr& s) {
        std::lock_guard<std::mutex> l(m);
        samples.emplace_back(NowSeconds(), *s);
      });
  auto latest = [&] {
    std::lock_guard<std::mutex> l(m);
    return samples.empty() ? std::make_pair(0.0, copycat_imitation::SimStatus()) : samples.back();
  };
  auto pause = [&](bool on) {
    std_srvs::SetBool srv;
    srv.request.data = on;
    for (int i = 0; i < 100; ++i) {
      if (ros::service::call(ns + "/sim/pause", srv)) return;
      ros::WallDuration(0.1).sleep();
    }
    throw FailedPrecondition(StrCat("bench ros: ", ns, "/sim/pause does not answer"));
  };
  pause(false);
  log << "bench ros: " << ns << " ..." << std::endl;
  for (int i = 0; i < 300 && latest().second.steps_total < 1000; ++i) ros::WallDuration(0.1).sleep();
  const auto first = latest();
  ros::WallDuration(seconds).sleep();
  const auto last = latest();
  pause(true);
  r.steps_per_s =
      (last.second.steps_total - first.second.steps_total) / std::max(last.first - first.first, 1e-9);
  r.missed = last.second.missed_ticks - first.second.missed_ticks;
  r.overruns = last.second.overruns - first.second.overruns;
  r.status = last.second;
  return r;
}

}  // namespace

int RunRosBench(const RosBenchOptions& o, std::ostream& out, std::ostream& log) {
  const std::string policy = MakeBenchPolicy();
  log << "bench ros: in-process loop ..." << std::endl;
  const double inproc = InProcessStepsPerSecond(policy, o.seconds);

  // The graph, in its own process group so it can be stopped whole.
  const std::string root = DataRoot();
  const char* rpp = std::getenv("ROS_PACKAGE_PATH");
  setenv("ROS_PACKAGE_PATH", (root + (rpp ? std::string(":") + rpp : "")).c_str(), 1);
  const std::string launch_log = "/tmp/copycat_bench_ros_launch.log";
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    FILE* f = std::freopen(launch_log.c_str(), "w", stdout);
    (void)f;
    dup2(fileno(stdout), fileno(stderr));
    const std::string arg = "policy:=" + policy;
    const std::string prio = "realtime_priority:=" + std::to_string(o.realtime_priority);
    execlp("roslaunch", "roslaunch", "copycat_imitation", "ros_bench.launch", arg.c_str(), prio.c_str(),
           static_cast<char*>(nullptr));
    _exit(127);
  }
  COPYCAT_CHECK_ARG(pid > 0, "bench ros: cannot start roslaunch");
  auto stop_graph = [&] {
    kill(-pid, SIGINT);
    int status = 0;
    waitpid(pid, &status, 0);
  };
  int argc = 1;
  char name[] = "copycat_bench_ros";
  char* argv[] = {name, nullptr};
  ros::init(argc, argv, "copycat_bench_ros",
            ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
  for (int i = 0; i < 200 && !ros::master::check(); ++i) ros::WallDuration(0.1).sleep();
  if (!ros::master::check()) {
    stop_graph();
    throw FailedPrecondition(StrCat("bench ros: no ROS master after 20 s (see ", launch_log, ")"));
  }
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  std::vector<LoopResult> loops;
  try {
    loops.push_back(MeasureLoop(nh, "tcp_lockstep", false, false, o.seconds, log));
    loops.push_back(MeasureLoop(nh, "inproc_lockstep", false, true, o.seconds, log));
    loops.push_back(MeasureLoop(nh, "tcp_realtime", true, false, o.seconds, log));
    loops.push_back(MeasureLoop(nh, "inproc_realtime", true, true, o.seconds, log));
  } catch (...) {
    stop_graph();
    std::remove(policy.c_str());
    throw;
  }
  stop_graph();
  std::remove(policy.c_str());

  Table t({"loop", "processes", "steps/s", "reaction p50 / p99 / max (us)", "missed ticks", "sim overruns"});
  for (const LoopResult& r : loops) {
    const auto& s = r.status;
    t.AddRow({r.realtime ? "real time 1 kHz" : "lock-step", r.in_process ? "1 (nodelets)" : "2 (TCP)",
              Format("%.0f", r.steps_per_s),
              Format("%.0f / %.0f / %.0f (%llu samples)", s.reaction_p50_us, s.reaction_p99_us,
                     s.reaction_max_us, static_cast<unsigned long long>(s.reaction_samples)),
              r.realtime ? Format("%llu", static_cast<unsigned long long>(r.missed)) : "-",
              r.realtime ? Format("%llu", static_cast<unsigned long long>(r.overruns)) : "-"});
  }
  t.AddRow({"lock-step without ROS (sim::Env + il::Policy)", "1", Format("%.0f", inproc), "-", "-", "-"});
  out << t.ToMarkdown();
  out << Format("lock-step over TCP / without ROS: %.3f\n", loops[0].steps_per_s / inproc);
  out << Format(
      "RESULT lockstep_steps_per_s=%.0f policy_p99_us=%.0f policy_tcp_p99_us=%.0f missed_ticks=%llu\n",
      loops[0].steps_per_s, loops[3].status.reaction_p99_us, loops[2].status.reaction_p99_us,
      static_cast<unsigned long long>(loops[3].missed));
  return 0;
}

}  // namespace copycat::bench
