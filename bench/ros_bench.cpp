#include "ros_bench.h"

#include <pthread.h>
#include <ros/ros.h>
#include <sched.h>
#include <signal.h>
#include <std_srvs/SetBool.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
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
#include "copycat_imitation/Action.h"
#include "copycat_imitation/Observation.h"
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

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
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
  if (o.realtime_priority > 0) {  // the measuring side too, before its ROS threads start
    sched_param sp{};
    sp.sched_priority = o.realtime_priority;
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0)
      log << "bench ros: SCHED_FIFO refused" << std::endl;
  }
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();

  // (1) Lock-step loop: steps_total of sim/status over time (no extra subscriber on the
  // loop's own topics).
  std::mutex status_mutex;
  std::vector<std::pair<double, uint64_t>> samples;
  ros::Subscriber status_sub = nh.subscribe<copycat_imitation::SimStatus>(
      "sim/status", 100, [&](const copycat_imitation::SimStatus::ConstPtr& m) {
        std::lock_guard<std::mutex> l(status_mutex);
        samples.emplace_back(NowSeconds(), m->steps_total);
      });
  auto latest = [&] {
    std::lock_guard<std::mutex> l(status_mutex);
    return samples.empty() ? std::make_pair(0.0, uint64_t{0}) : samples.back();
  };
  for (int i = 0; i < 300 && latest().second < 2000; ++i) ros::WallDuration(0.1).sleep();
  const auto first = latest();
  ros::WallDuration(o.seconds).sleep();
  const auto last = latest();
  const double graph = (last.second - first.second) / std::max(last.first - first.first, 1e-9);
  status_sub.shutdown();

  // (2) Latency of the second policy_node at 1 kHz, with the loop above paused (2 cores).
  std_srvs::SetBool pause;
  pause.request.data = true;
  if (!ros::service::call("sim/pause", pause))
    log << "bench ros: could not pause the lock-step loop" << std::endl;
  std::mutex mutex;
  std::vector<double> sent(static_cast<size_t>(o.seconds * 1000) + 10, 0), latency_us;
  ros::Publisher pub = nh.advertise<copycat_imitation::Observation>("lat/observation", 100);
  ros::Subscriber act_sub = nh.subscribe<copycat_imitation::Action>(
      "lat/action", 1000,
      [&](const copycat_imitation::Action::ConstPtr& m) {
        const double now = NowSeconds();
        std::lock_guard<std::mutex> l(mutex);
        if (m->step < sent.size() && sent[m->step] > 0) latency_us.push_back((now - sent[m->step]) * 1e6);
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  for (int i = 0; i < 200 && (pub.getNumSubscribers() == 0 || act_sub.getNumPublishers() == 0); ++i) {
    ros::WallDuration(0.05).sleep();
  }
  ros::WallDuration(0.5).sleep();
  copycat_imitation::Observation msg;
  msg.positions.assign(5, 0.1);
  const double start = NowSeconds();
  for (uint32_t k = 0; k + 1 < sent.size(); ++k) {
    const double due = start + k * 1e-3;
    const double wait = due - NowSeconds();
    if (wait > 0) ros::WallDuration(wait).sleep();
    msg.step = k;
    msg.positions[0] = 0.1 + 1e-4 * k;
    {
      std::lock_guard<std::mutex> l(mutex);
      sent[k] = NowSeconds();
    }
    pub.publish(msg);
  }
  ros::WallDuration(0.5).sleep();
  stop_graph();
  std::remove(policy.c_str());
  std::vector<double> lat;
  {
    std::lock_guard<std::mutex> l(mutex);
    lat = latency_us;
  }
  const double p50 = Percentile(lat, 0.5), p99 = Percentile(lat, 0.99);

  Table t({"measurement", "this project", "reference", "ratio"});
  t.AddRow({"Hopper lock-step sim + policy loop (steps/s)", Format("%.0f over topics", graph),
            Format("%.0f in-process", inproc), Format("%.3f", graph / inproc)});
  t.AddRow({"policy_node observation -> action at 1 kHz (us)",
            Format("p50 %.0f, p99 %.0f (%zu of %zu answered)", p50, p99, lat.size(), sent.size() - 1), "-",
            "-"});
  out << t.ToMarkdown();
  out << Format("RESULT lockstep_steps_per_s=%.0f policy_p99_us=%.0f\n", graph, p99);
  return 0;
}

}  // namespace copycat::bench
