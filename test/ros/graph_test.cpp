// rostests of the node graph (launch files under test/ros/*.test pick the tests with
// --gtest_filter): the graph-recorded bag equals the in-process one, the recorder survives
// SIGINT, a policy is hot-swapped into a 500 Hz loop, bad input is rejected while the loop
// keeps running.
#include <gtest/gtest.h>
#include <ros/master.h>
#include <ros/ros.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Float64MultiArray.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <signal.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <topic_tools/shape_shifter.h>
#include <unistd.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "copycat/common/paths.h"
#include "copycat/common/rng.h"
#include "copycat/data/demonstrations.h"
#include "copycat/il/dagger.h"
#include "copycat/il/policy.h"
#include "copycat/il/trainer.h"
#include "copycat/rl/trpo.h"
#include "copycat_imitation/Action.h"
#include "copycat_imitation/FullState.h"
#include "copycat_imitation/LoadPolicy.h"
#include "copycat_imitation/Observation.h"
#include "copycat_imitation/QueryExpert.h"
#include "copycat_imitation/Reset.h"
#include "copycat_imitation/RunRound.h"
#include "copycat_imitation/SimStatus.h"
#include "copycat_imitation/StepInfo.h"
#include "copycat_ros/demo_bag.h"

namespace {

using copycat_imitation::LoadPolicy;

std::string Param(const std::string& name, const std::string& def) {
  std::string v;
  ros::NodeHandle("~").param(name, v, def);
  return v;
}

// Reads the bag once it is complete (its metadata is written at close) and newer than `since`.
bool WaitForBag(const std::string& path, double timeout_s, std::time_t since) {
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::WallTime::now() < until) {
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && st.st_mtime >= since) {
      try {
        copycat_ros::ReadDemoBag(path);
        return true;
      } catch (const std::exception&) {
      }
    }
    ros::WallDuration(0.2).sleep();
  }
  return false;
}

struct RawMessage {
  std::string topic;
  ros::Time time;
  std::string bytes;
};

std::vector<RawMessage> ReadRaw(const std::string& path) {
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  std::vector<RawMessage> out;
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    auto s = m.instantiate<topic_tools::ShapeShifter>();
    std::vector<uint8_t> buf(s->size());
    ros::serialization::OStream os(buf.data(), static_cast<uint32_t>(buf.size()));
    s->write(os);
    out.push_back({m.getTopic(), m.getTime(), std::string(buf.begin(), buf.end())});
  }
  return out;
}

// Observations and actions seen on the topics, by (episode, step).
class Tap {
 public:
  Tap() {
    ros::NodeHandle nh;
    obs_ = nh.subscribe("observation", 10000, &Tap::OnObs, this, ros::TransportHints().tcpNoDelay());
    act_ = nh.subscribe("action", 10000, &Tap::OnAct, this, ros::TransportHints().tcpNoDelay());
    info_ = nh.subscribe("step_info", 10000, &Tap::OnInfo, this);
    status_ = nh.subscribe("sim/status", 100, &Tap::OnStatus, this);
  }
  std::mutex mutex;
  std::vector<std::pair<uint32_t, uint32_t>> observations;
  std::vector<copycat_imitation::Action> actions;
  std::vector<ros::WallTime> action_times;
  int dones = 0;
  copycat_imitation::SimStatus status;

 private:
  void OnObs(const copycat_imitation::Observation::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex);
    observations.emplace_back(m->episode, m->step);
  }
  void OnAct(const copycat_imitation::Action::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex);
    actions.push_back(*m);
    action_times.push_back(ros::WallTime::now());
  }
  void OnInfo(const copycat_imitation::StepInfo::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex);
    if (m->terminated || m->truncated) ++dones;
  }
  void OnStatus(const copycat_imitation::SimStatus::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex);
    status = *m;
  }
  ros::Subscriber obs_, act_, info_, status_;
};

TEST(RecordGraph, BagEqualsInProcessRecordingMessageForMessage) {
  const std::string graph_bag = Param("graph_bag", "");
  const int seed = 3, transitions = 500;
  Tap tap;
  ASSERT_TRUE(WaitForBag(graph_bag, 60, std::time(nullptr) - 60)) << graph_bag;

  // The same recording in-process.
  auto expert = copycat::rl::Expert::Load(copycat::rl::ShippedExpertPath("hopper"));
  copycat::sim::EnvOptions env;
  env.robot = "hopper";
  env.clip_actions = true;
  copycat::data::DemoSet set = copycat::data::Record(env, *expert, transitions, seed);
  set.expert_checksum = expert->checksum();
  set.expert_path = copycat::rl::ShippedExpertPath("hopper");
  const std::string local = graph_bag + ".inprocess.bag";
  copycat_ros::WriteDemoBag(local, set);

  const auto a = ReadRaw(graph_bag), b = ReadRaw(local);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 4u * transitions);
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].topic, b[i].topic) << i;
    ASSERT_EQ(a[i].time, b[i].time) << i;
    ASSERT_EQ(a[i].bytes, b[i].bytes) << "message " << i << " on " << a[i].topic;
  }
}

TEST(RecordGraph, LockStepTopicsAreContiguousAndAnsweredOnce) {
  Tap tap;
  ros::WallDuration(1.5).sleep();
  // The tap hears observations and actions on two connections, so at an arbitrary moment
  // under load the action stream can lag a few messages behind: pause the loop and wait
  // until both streams are quiet before counting (every published message has arrived).
  std_srvs::SetBool pause;
  pause.request.data = true;
  ASSERT_TRUE(ros::service::call("sim/pause", pause));
  size_t last_obs = 0, last_act = 0;
  for (int quiet = 0, i = 0; quiet < 5 && i < 200; ++i) {
    ros::WallDuration(0.1).sleep();
    std::lock_guard<std::mutex> l(tap.mutex);
    quiet = tap.observations.size() == last_obs && tap.actions.size() == last_act ? quiet + 1 : 0;
    last_obs = tap.observations.size();
    last_act = tap.actions.size();
  }
  pause.request.data = false;
  ASSERT_TRUE(ros::service::call("sim/pause", pause));
  std::lock_guard<std::mutex> l(tap.mutex);
  ASSERT_GT(tap.observations.size(), 100u);
  std::map<std::pair<uint32_t, uint32_t>, int> answered;
  for (const auto& a : tap.actions) ++answered[{a.episode, a.step}];
  for (size_t i = 1; i < tap.observations.size(); ++i) {
    const auto& [e0, s0] = tap.observations[i - 1];
    const auto& [e1, s1] = tap.observations[i];
    EXPECT_TRUE((e1 == e0 && s1 == s0 + 1) || (e1 == e0 + 1 && s1 == 0))
        << e0 << ":" << s0 << " -> " << e1 << ":" << s1;
  }
  // Answered once each, from the first observation the tap heard answered (its two
  // subscriptions connect one after the other).
  size_t i0 = 0;
  while (i0 < tap.observations.size() && answered.count(tap.observations[i0]) == 0) ++i0;
  ASSERT_LT(i0 + 100, tap.observations.size());
  for (size_t i = i0; i + 1 < tap.observations.size(); ++i) EXPECT_EQ(answered[tap.observations[i]], 1) << i;
}

TEST(RecordGraph, RecorderStoppedBySigintKeepsItsFinishedEpisodes) {
  Tap tap;
  const std::string bag = Param("graph_bag", "") + ".sigint.bag";
  std::remove(bag.c_str());
  const std::time_t start = std::time(nullptr);
  // The recorder binary sits next to this one (the devel space's lib/copycat_imitation).
  char self[4096] = {0};
  ASSERT_GT(readlink("/proc/self/exe", self, sizeof(self) - 1), 0);
  const std::string exe = std::string(self).substr(0, std::string(self).rfind('/')) + "/demo_recorder";
  const std::string out_arg = "_out:=" + bag;
  const pid_t pid = fork();
  if (pid == 0) {
    execl(exe.c_str(), exe.c_str(), "__name:=sigint_recorder", out_arg.c_str(), "_transitions:=10000000",
          "_seed:=3", static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_GT(pid, 0);
  // Under load the recorder can take seconds to start and subscribe, while the free-running
  // graph finishes episodes meanwhile: count only the episodes that end after the master
  // lists the recorder on all four of its topics (the second of them is then one it saw whole).
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(90);
  auto recorder_subscribed = [] {
    XmlRpc::XmlRpcValue request, response, payload;
    request[0] = ros::this_node::getName();
    if (!ros::master::execute("getSystemState", request, response, payload, false)) return false;
    int topics = 0;
    for (int i = 0; i < payload[1].size(); ++i) {
      const std::string topic = payload[1][i][0];
      for (int j = 0; j < payload[1][i][1].size(); ++j) {
        if (std::string(payload[1][i][1][j]) == "/sigint_recorder" &&
            (topic == "/observation" || topic == "/full_state" || topic == "/action" ||
             topic == "/step_info")) {
          ++topics;
        }
      }
    }
    return topics == 4;
  };
  while (!recorder_subscribed()) {
    ASSERT_LT(ros::WallTime::now(), until) << "the recorder never subscribed";
    ros::WallDuration(0.05).sleep();
  }
  int dones_at_subscription = 0;
  {
    std::lock_guard<std::mutex> l(tap.mutex);
    dones_at_subscription = tap.dones;
  }
  for (;;) {
    {
      std::lock_guard<std::mutex> l(tap.mutex);
      if (tap.dones >= dones_at_subscription + 3) break;
    }
    ASSERT_LT(ros::WallTime::now(), until) << "the graph did not finish episodes";
    ros::WallDuration(0.05).sleep();
  }
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  ASSERT_TRUE(WaitForBag(bag, 10, start)) << bag;
  copycat_ros::BagReadReport report;
  const copycat::data::DemoSet set = copycat_ros::ReadDemoBag(bag, &report);
  EXPECT_GE(set.episodes.size(), 1u);
  EXPECT_EQ(report.dropped_unfinished_episodes, 0);  // only whole episodes were written
  for (const auto& ep : set.episodes) EXPECT_GT(ep.length(), 0);
}

// Two small hopper policies with different weights (their checksums tell them apart).
std::string MakePolicy(const std::string& path, uint64_t seed, const std::string& robot = "hopper",
                       int obs = 5, int act = 3, const std::vector<std::string>& joints = {}) {
  copycat::il::PolicyInfo info;
  info.method = "bc_oh";
  info.robot = robot;
  info.obs_dim = obs;
  info.act_dim = act;
  info.joints = joints;
  copycat::il::FcaOptions o;
  copycat::il::ApplyMethod("bc_oh", &o);
  o.width = 64;
  o.embedding = 16;
  copycat::il::Policy p(info, o, seed);
  p.Save(path);
  return path;
}

LoadPolicy::Response Load(const std::string& path, double timeout_s = 2.0) {
  LoadPolicy srv;
  srv.request.path = path;
  srv.request.timeout_s = timeout_s;
  EXPECT_TRUE(ros::service::waitForService("policy/load_policy", ros::Duration(20)));
  EXPECT_TRUE(ros::service::call("policy/load_policy", srv));
  return srv.response;
}

TEST(HotSwap, RealtimeLoopSwapsAtATickWithoutMissingOrDuplicatingTicks) {
  const std::string dir = ::testing::TempDir();
  const std::string a = MakePolicy(dir + "/swap_a.ckpt", 1), b = MakePolicy(dir + "/swap_b.ckpt", 2);
  Tap tap;
  const LoadPolicy::Response ra = Load(a);
  ASSERT_EQ(ra.status, LoadPolicy::Response::OK) << ra.message;
  ros::WallDuration(1.0).sleep();
  size_t obs0, act0;
  copycat_imitation::SimStatus s0;
  {
    std::lock_guard<std::mutex> l(tap.mutex);
    obs0 = tap.observations.size();
    act0 = tap.actions.size();
    s0 = tap.status;
  }
  ros::WallDuration(5.0).sleep();
  const ros::WallTime asked = ros::WallTime::now();
  const LoadPolicy::Response rb = Load(b);
  ASSERT_EQ(rb.status, LoadPolicy::Response::OK) << rb.message;
  ASSERT_NE(rb.checksum, ra.checksum);
  ros::WallDuration(5.0).sleep();
  ros::WallDuration(0.5).sleep();  // the last status
  std::lock_guard<std::mutex> l(tap.mutex);
  const copycat_imitation::SimStatus& s1 = tap.status;
  const uint64_t steps = s1.steps_total - s0.steps_total;
  EXPECT_GT(steps, 4000u);  // >= 10 s at 500 Hz (less what the status period hides)
  // In one process (hot_swap.test loads sim and policy as nodelets) every action is latched
  // before its tick: none missed, none late, whatever the machine's load.
  const uint64_t missed = s1.missed_ticks - s0.missed_ticks,
                 late = s1.duplicate_actions - s0.duplicate_actions;
  RecordProperty("ticks", std::to_string(steps));
  RecordProperty("sim_overruns", std::to_string(s1.overruns - s0.overruns));
  RecordProperty("reaction_p99_us", std::to_string(s1.reaction_p99_us));
  EXPECT_EQ(missed, 0u);
  EXPECT_EQ(late, 0u);
  EXPECT_EQ(s1.rejected_actions, s0.rejected_actions) << s1.last_error;
  EXPECT_GE(s1.reaction_samples, s0.reaction_samples + steps);
  // Every observation in the window answered exactly once; A until the swap, then B only.
  // Observations and actions reach this tap on two connections, each in order but not in step
  // with each other: an action may arrive before its observation (so every action counts, also
  // those before act0), and the newest observations may still wait for theirs (so the window
  // ends at the last answered observation; every one before it must be answered too).
  std::map<std::pair<uint32_t, uint32_t>, int> answered;
  for (const auto& a : tap.actions) ++answered[{a.episode, a.step}];
  size_t end = obs0;
  for (size_t i = obs0; i < tap.observations.size(); ++i) {
    if (answered.count(tap.observations[i])) end = i + 1;
  }
  EXPECT_GT(end - obs0, steps / 2) << "too few answered observations in the window";
  for (size_t i = obs0; i < end; ++i) {
    ASSERT_EQ(answered[tap.observations[i]], 1)
        << "observation " << tap.observations[i].first << ":" << tap.observations[i].second;
  }
  bool seen_b = false;
  for (size_t i = act0; i < tap.actions.size(); ++i) {
    const std::string& src = tap.actions[i].source;
    if (src == rb.checksum) seen_b = true;
    if (seen_b) {
      ASSERT_EQ(src, rb.checksum) << "action " << i << " after the swap came from " << src;
    } else {
      ASSERT_EQ(src, ra.checksum);
      ASSERT_LT(tap.action_times[i], asked + ros::WallDuration(0.5));
    }
  }
  EXPECT_TRUE(seen_b);
}

TEST(BadInput, RejectedWhileTheLoopKeepsRunning) {
  const std::string dir = ::testing::TempDir();
  const std::string a = MakePolicy(dir + "/bad_a.ckpt", 1);
  Tap tap;
  ros::NodeHandle nh;
  ros::Publisher bad = nh.advertise<copycat_imitation::Action>("action", 10);
  const LoadPolicy::Response ra = Load(a);
  ASSERT_EQ(ra.status, LoadPolicy::Response::OK) << ra.message;
  ros::WallDuration(1.0).sleep();
  auto steps = [&] {
    std::lock_guard<std::mutex> l(tap.mutex);
    return tap.status.steps_total;
  };
  auto status = [&] {
    std::lock_guard<std::mutex> l(tap.mutex);
    return tap.status;
  };
  for (int i = 0; i < 200 && bad.getNumSubscribers() == 0; ++i) ros::WallDuration(0.05).sleep();
  ASSERT_GT(bad.getNumSubscribers(), 0u);
  ros::WallDuration(0.3).sleep();
  const auto before = status();
  // Wrong length, then NaN: rejected with a message that says what was wrong.
  copycat_imitation::Action m;
  m.episode = before.episode;
  m.step = before.step;
  m.action = {0.1, 0.2};
  bad.publish(m);
  ros::WallDuration(0.5).sleep();
  auto s = status();
  EXPECT_GE(s.rejected_actions, before.rejected_actions + 1);
  EXPECT_NE(s.last_error.find("has 2 values"), std::string::npos) << s.last_error;
  m.action = {0.1, std::nan(""), 0.3};
  bad.publish(m);
  ros::WallDuration(0.5).sleep();
  s = status();
  EXPECT_GE(s.rejected_actions, before.rejected_actions + 2);
  EXPECT_NE(s.last_error.find("non-finite"), std::string::npos) << s.last_error;
  EXPECT_GT(steps(), before.steps_total + 100) << "the loop stopped";

  // Policies that must not get control: missing, corrupt, another robot's.
  EXPECT_EQ(Load(dir + "/nope.ckpt").status, LoadPolicy::Response::NOT_FOUND);
  const std::string corrupt = dir + "/corrupt.ckpt";
  {
    std::ifstream in(a, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    bytes[bytes.size() / 2] ^= 0x5a;
    std::ofstream(corrupt, std::ios::binary) << bytes;
  }
  const auto rc = Load(corrupt);
  EXPECT_EQ(rc.status, LoadPolicy::Response::CORRUPT);
  EXPECT_NE(rc.message.find("checksum"), std::string::npos) << rc.message;
  // Finite weights whose action overflows: refused by the probe run, not installed.
  {
    auto p = copycat::il::Policy::Load(MakePolicy(dir + "/overflow.ckpt", 4));
    std::vector<copycat::nn::Param> f = p->model().decoder().Params();
    for (auto& w : f) w.value->setConstant(3e38f);  // finite, but the products overflow to inf
    p->Save(dir + "/overflow.ckpt");
  }
  const auto ro = Load(dir + "/overflow.ckpt");
  EXPECT_EQ(ro.status, LoadPolicy::Response::CORRUPT) << ro.message;
  EXPECT_NE(ro.message.find("not finite"), std::string::npos) << ro.message;
  EXPECT_EQ(ro.checksum, ra.checksum);
  // A NaN weight: refused when the checkpoint is read.
  {
    auto p = copycat::il::Policy::Load(MakePolicy(dir + "/nan.ckpt", 5));
    p->model().encoder().Params()[0].value->coeffRef(0, 0) = std::nanf("");
    p->Save(dir + "/nan.ckpt");
  }
  const auto rn = Load(dir + "/nan.ckpt");
  EXPECT_EQ(rn.status, LoadPolicy::Response::CORRUPT) << rn.message;
  EXPECT_NE(rn.message.find("non-finite"), std::string::npos) << rn.message;
  const auto ri = Load(MakePolicy(dir + "/walker.ckpt", 3, "walker2d", 8, 6));
  EXPECT_EQ(ri.status, LoadPolicy::Response::INCOMPATIBLE) << ri.message;
  EXPECT_EQ(ri.checksum, ra.checksum);  // A is still in control
  const uint64_t mid = steps();
  ros::WallDuration(0.5).sleep();
  EXPECT_GT(steps(), mid + 50) << "the loop stopped after the rejected policies";

  // /clock goes out at most ~clock_rate_hz (100) in wall time (and at each episode's start),
  // not at every step: counted over a measured wall-time window while the loop steps.
  {
    std::mutex clock_mutex;
    int clocks = 0;
    ros::Subscriber clock_sub = nh.subscribe<rosgraph_msgs::Clock>(
        "/clock", 10000, [&](const rosgraph_msgs::Clock::ConstPtr&) {
          std::lock_guard<std::mutex> l(clock_mutex);
          ++clocks;
        });
    for (int i = 0; i < 200 && clock_sub.getNumPublishers() == 0; ++i) ros::WallDuration(0.05).sleep();
    ASSERT_GT(clock_sub.getNumPublishers(), 0u) << "no /clock publisher in a lock-step graph";
    ros::WallDuration(0.3).sleep();
    const auto at_start = status();
    const ros::WallTime t0 = ros::WallTime::now();
    {
      std::lock_guard<std::mutex> l(clock_mutex);
      clocks = 0;
    }
    ros::WallDuration(1.5).sleep();
    int counted;
    {
      std::lock_guard<std::mutex> l(clock_mutex);
      counted = clocks;
    }
    const double window = (ros::WallTime::now() - t0).toSec();
    const auto at_end = status();
    const double episodes = static_cast<double>(at_end.episode - at_start.episode);
    EXPECT_GT(counted, 0);
    // At most one per 10 ms of the window (plus one for a message in flight at each edge) and
    // one per episode started in it.
    EXPECT_LE(counted, window / 0.01 + 2 + episodes) << counted << " /clock messages in " << window << " s";
  }

  // Services around pause: step needs pause; reset while paused works and stays paused.
  std_srvs::Trigger step;
  ASSERT_TRUE(ros::service::call("sim/step", step));
  EXPECT_FALSE(step.response.success);
  EXPECT_NE(step.response.message.find("works while paused only (call ~pause true first)"), std::string::npos)
      << step.response.message;
  std_srvs::SetBool pause;
  pause.request.data = true;
  ASSERT_TRUE(ros::service::call("sim/pause", pause));
  ros::WallDuration(0.3).sleep();
  const uint64_t paused_at = steps();
  ros::WallDuration(0.5).sleep();
  EXPECT_EQ(steps(), paused_at) << "stepped while paused";
  copycat_imitation::Reset reset;
  reset.request.use_seed = true;
  reset.request.seed = 42;
  ASSERT_TRUE(ros::service::call("sim/reset", reset));
  EXPECT_TRUE(reset.response.ok);
  EXPECT_NE(reset.response.message.find("paused"), std::string::npos) << reset.response.message;
  ASSERT_TRUE(ros::service::call("sim/step", step));
  EXPECT_TRUE(step.response.success) << step.response.message;
  ros::WallDuration(0.5).sleep();
  EXPECT_EQ(steps(), paused_at + 1);
  pause.request.data = false;
  ASSERT_TRUE(ros::service::call("sim/pause", pause));
  ros::WallDuration(0.5).sleep();
  EXPECT_GT(steps(), paused_at + 50);
}

TEST(DaggerGraph, TwoRoundsSwapThePolicyAndGrowTheDataByTheQueries) {
  // The round-0 inputs: expert demonstrations and a BC-OH policy briefly trained on them.
  const std::string demos = "/tmp/copycat_rostest_dagger_demos.bag",
                    round0 = "/tmp/copycat_rostest_dagger_round0.ckpt";
  auto expert = copycat::rl::Expert::Load(copycat::rl::ShippedExpertPath("hopper"));
  copycat::sim::EnvOptions env;
  env.robot = "hopper";
  env.clip_actions = true;
  const copycat::data::DemoSet set = copycat::data::Record(env, *expert, 1000, 1);
  copycat_ros::WriteDemoBag(demos, set);
  copycat::il::TrainOptions t = copycat::il::ResolveTrainOptions("bc_oh", "", "hopper", 200);
  copycat::il::Train(set, t, round0);
  const LoadPolicy::Response r0 = Load(round0);
  ASSERT_EQ(r0.status, LoadPolicy::Response::OK) << r0.message;
  Tap tap;

  ASSERT_TRUE(ros::service::waitForService("dagger/run_round", ros::Duration(20)));
  std::string last_checksum = r0.checksum;
  int64_t windows = 0;
  for (int round = 1; round <= 2; ++round) {
    copycat_imitation::RunRound srv;
    srv.request.queries = 30;
    srv.request.timeout_s = 60;
    ASSERT_TRUE(ros::service::call("dagger/run_round", srv));
    ASSERT_TRUE(srv.response.ok) << srv.response.message;
    EXPECT_EQ(srv.response.round, round);
    EXPECT_EQ(srv.response.queries, 30);
    EXPECT_EQ(srv.response.total_queries, 30 * round);
    if (round == 1) {
      EXPECT_EQ(srv.response.dataset_windows, (set.transitions() - 1) + 30);  // 1 episode: T-1 windows
    } else {
      EXPECT_EQ(srv.response.dataset_windows, windows + 30);
    }
    windows = srv.response.dataset_windows;
    // The new policy is the one acting now.
    ros::WallDuration(0.5).sleep();
    std::lock_guard<std::mutex> l(tap.mutex);
    ASSERT_FALSE(tap.actions.empty());
    EXPECT_NE(tap.actions.back().source, last_checksum) << "round " << round << " did not swap the policy";
    last_checksum = tap.actions.back().source;
  }
  // The aggregated data on disk holds every sample.
  const copycat::data::DemoSet agg = copycat_ros::ReadDemoBag("/tmp/copycat_rostest_dagger/aggregated.bag");
  EXPECT_EQ(copycat::il::CountWindows(agg, 2), windows);
  // The batched query service counts against the same budget (100): 40 left.
  copycat_imitation::QueryExpert q;
  q.request.count = 41;
  q.request.states.assign(41 * 11, 0.0);
  ASSERT_TRUE(ros::service::call("dagger/query_expert", q));
  EXPECT_EQ(q.response.status, q.response.BUDGET_EXHAUSTED) << q.response.message;
  q.request.count = 40;
  q.request.states.assign(40 * 11, 0.0);
  ASSERT_TRUE(ros::service::call("dagger/query_expert", q));
  EXPECT_EQ(q.response.status, q.response.OK) << q.response.message;
  EXPECT_EQ(q.response.actions.size(), 40u * 3);
  EXPECT_EQ(q.response.queries_left, 0);
  // A round beyond the budget fails and leaves the policy in control.
  copycat_imitation::RunRound over;
  over.request.queries = 1;
  ASSERT_TRUE(ros::service::call("dagger/run_round", over));
  EXPECT_FALSE(over.response.ok);
  EXPECT_EQ(over.response.round, 2);
}

}  // namespace

// Every link of the robot's URDF (bodies and the joints' virtual links) resolves on tf from
// `world` at the stamp of the sim's first observation and at now(): robot_description can be
// shown as is, in lock-step (sim time) and in real time (wall time).
TEST(TfLinks, EveryUrdfLinkResolvesFromWorldAtTheFirstObservation) {
  ros::NodeHandle nh;
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  std::mutex mutex;
  ros::Time first;
  const boost::function<void(const copycat_imitation::Observation::ConstPtr&)> on_observation =
      [&](const copycat_imitation::Observation::ConstPtr& o) {
        std::lock_guard<std::mutex> lock(mutex);
        if (first.isZero()) first = o->header.stamp;
      };
  const boost::function<void(const copycat_imitation::FullState::ConstPtr&)> on_full =
      [](const copycat_imitation::FullState::ConstPtr&) {};
  auto sub = nh.subscribe<copycat_imitation::Observation>("observation", 10, on_observation);
  auto full = nh.subscribe<copycat_imitation::FullState>("full_state", 10, on_full);
  // Lock-step starts once an action publisher is there too (none is sent: step 0 is enough).
  ros::Publisher action = nh.advertise<copycat_imitation::Action>("action", 1);
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(60);
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (!first.isZero()) break;
    }
    ASSERT_LT(ros::WallTime::now(), until) << "no observation from the sim";
    ros::WallDuration(0.05).sleep();
  }
  const std::string robot = Param("robot", "hopper");
  const std::string path = copycat::FindDataFile("models/urdf/" + robot + ".urdf");
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(path);
  ASSERT_TRUE(urdf != nullptr) << path;
  std::vector<urdf::LinkSharedPtr> links;
  urdf->getLinks(links);
  int resolved = 0;
  // In view.launch robot_state_publisher makes the transforms from joint_states, and the sim
  // does not wait for it: the first steps can precede its first transforms, so those graphs
  // check at now() only (at_first_observation false).
  const bool at_first = Param("at_first_observation", "true") == "true";
  for (const auto& link : links) {
    if (link->name == "world") continue;
    std::string error;
    if (at_first) {
      EXPECT_TRUE(buffer.canTransform("world", link->name, first, ros::Duration(30), &error))
          << link->name << ": " << error;
    }
    ++resolved;
  }
  EXPECT_GE(resolved, 7);  // hopper: 4 bodies and its 3 root-joint links at least
  // And at ros::Time::now(): in lock-step the graph runs on the sim's /clock, in real time on
  // the wall clock, and the stamps follow, so a lookup at now() neither extrapolates nor fails.
  const bool lockstep = Param("mode", "lockstep") == "lockstep";
  EXPECT_EQ(ros::Time::isSimTime(), lockstep);
  if (lockstep) {
    ASSERT_TRUE(ros::Time::waitForValid(ros::WallDuration(30)));
  }
  // A stamp taken before the publisher's first transforms can never resolve (in view.launch
  // robot_state_publisher may start after the sim's first observation, as above), so now() is
  // read once every link resolves at its latest data.
  for (const auto& link : links) {
    if (link->name == "world") continue;
    std::string error;
    ASSERT_TRUE(buffer.canTransform("world", link->name, ros::Time(0), ros::Duration(30), &error))
        << link->name << " (latest): " << error;
  }
  for (const auto& link : links) {
    if (link->name == "world") continue;
    std::string error;
    EXPECT_TRUE(buffer.canTransform("world", link->name, ros::Time::now(), ros::Duration(30), &error))
        << link->name << " at now(): " << error;
  }
}


// policy_node ~io:=standard on the test arm's robot file (none of the six robots), fed by this
// test's own joint_states (no sim: the test controls what arrives), commanding on `command`.
// Every safety feature in turn: commands within the file's limits and finite, nothing until
// every observed joint was heard, a NaN state refused and counted, the watchdog stops the
// commands when joint_states stops, the e-stop stops them until released, and /diagnostics
// reports it all.
TEST(StandardPolicy, AGuardedPolicyInARosControlLoop) {
  const std::string dir = ::testing::TempDir();
  const std::string policy = MakePolicy(dir + "/arm_policy.ckpt", 11, "three_link_arm", 5, 3);
  const std::string robot = std::string(COPYCAT_SOURCE_DIR) + "/test/data/robots/three_link_arm.yaml";
  ros::NodeHandle nh;
  std::mutex m;
  std::vector<std::vector<double>> commands;
  diagnostic_msgs::DiagnosticStatus diag;
  ros::Subscriber cmd_sub = nh.subscribe<std_msgs::Float64MultiArray>(
      "command", 1000, [&](const std_msgs::Float64MultiArray::ConstPtr& c) {
        std::lock_guard<std::mutex> l(m);
        commands.push_back(c->data);
      });
  ros::Subscriber diag_sub = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 10, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& a) {
        std::lock_guard<std::mutex> l(m);
        for (const auto& st : a->status) {
          if (st.name.find("std_policy") != std::string::npos) diag = st;
        }
      });
  ros::Publisher states = nh.advertise<sensor_msgs::JointState>("joint_states", 100);
  ros::Publisher estop = nh.advertise<std_msgs::Bool>("estop", 1, /*latch=*/true);
  char self[4096] = {0};
  ASSERT_GT(readlink("/proc/self/exe", self, sizeof(self) - 1), 0);
  const std::string exe = std::string(self).substr(0, std::string(self).rfind('/')) + "/policy_node";
  const std::string a1 = "_robot_config:=" + robot, a2 = "_policy:=" + policy;
  const pid_t pid = fork();
  if (pid == 0) {
    execl(exe.c_str(), exe.c_str(), "__name:=std_policy", "_io:=standard", a1.c_str(), a2.c_str(),
          "_stale_after_s:=0.2", static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_GT(pid, 0);
  const auto count = [&] {
    std::lock_guard<std::mutex> l(m);
    return commands.size();
  };
  const auto diag_value = [&](const std::string& key) {
    std::lock_guard<std::mutex> l(m);
    for (const auto& kv : diag.values) {
      if (kv.key == key) return kv.value;
    }
    return std::string();
  };
  // Publishes joint_states for `seconds`: `joints` with positions `q`.
  const auto publish = [&](double seconds, std::vector<std::string> joints, std::vector<double> q) {
    const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::WallTime::now() < until) {
      sensor_msgs::JointState js;
      js.header.stamp = ros::Time::now();
      js.name = joints;
      js.position = q;
      states.publish(js);
      ros::WallDuration(0.01).sleep();
    }
  };
  const std::vector<std::string> all = {"target_y", "wrist", "shoulder", "extra_joint", "elbow", "target_x"};
  const std::vector<double> q = {0.1, 0.3, -0.2, 5.0, 0.4, 0.25};
  for (int i = 0; i < 400 && (states.getNumSubscribers() == 0 || cmd_sub.getNumPublishers() == 0); ++i) {
    ros::WallDuration(0.05).sleep();
  }
  ASSERT_GT(states.getNumSubscribers(), 0u) << "policy_node never subscribed";
  // Four of the five observed joints only: it never commands.
  publish(1.0, {"shoulder", "elbow", "wrist", "target_x"}, {0.1, 0.2, 0.3, 0.4});
  EXPECT_EQ(count(), 0u) << "commanded with a joint (target_y) never heard";
  // All of them, shuffled, with an extra joint: commands, within limits and finite.
  publish(2.0, all, q);
  const size_t running = count();
  EXPECT_GT(running, 10u);
  {
    std::lock_guard<std::mutex> l(m);
    for (const auto& c : commands) {
      ASSERT_EQ(c.size(), 3u);
      EXPECT_TRUE(std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2]));
      EXPECT_TRUE(c[0] >= -1 && c[0] <= 1 && c[1] >= -1 && c[1] <= 1 && c[2] >= -0.5 && c[2] <= 0.5)
          << c[0] << " " << c[1] << " " << c[2];
    }
  }
  // A NaN position: refused and counted (diagnostics), never turned into a command.
  publish(0.2, all, {0.1, std::nan(""), -0.2, 5.0, 0.4, 0.25});
  publish(1.5, all, q);
  EXPECT_NE(diag_value("refused_joint_states"), "") << "no diagnostics from policy_node";
  EXPECT_NE(diag_value("refused_joint_states"), "0");
  EXPECT_NE(diag_value("last_refused_joint_state").find("joint 'wrist' has position nan"), std::string::npos)
      << diag_value("last_refused_joint_state");
  // joint_states stops: within stale_after_s (0.2 s) the commands stop too.
  ros::WallDuration(0.5).sleep();
  const size_t stopped = count();
  ros::WallDuration(0.7).sleep();
  EXPECT_EQ(count(), stopped) << "still commanding on stale joint_states";
  ros::WallDuration(1.2).sleep();  // the next diagnostics say so
  EXPECT_NE(diag_value("watchdog_trips"), "0");
  // The e-stop: no command while engaged, though joint_states is fresh; back when released.
  std_msgs::Bool b;
  b.data = true;
  estop.publish(b);
  ros::WallDuration(0.5).sleep();
  const size_t before_estop = count();
  publish(1.0, all, q);
  EXPECT_EQ(count(), before_estop) << "commanded while the e-stop was engaged";
  b.data = false;
  estop.publish(b);
  publish(1.0, all, q);
  EXPECT_GT(count(), before_estop) << "did not resume after the e-stop was released";
  EXPECT_NE(diag_value("reaction_latency_s"), "");
  // ~load_policy: what cannot drive this robot file is refused, naming why; the one that can
  // takes control between two ticks, and the commands go on.
  const auto load = [&](const std::string& path) {
    LoadPolicy srv;
    srv.request.path = path;
    EXPECT_TRUE(ros::service::waitForService("std_policy/load_policy", ros::Duration(20)));
    std::thread states_meanwhile([&] { publish(0.5, all, q); });
    EXPECT_TRUE(ros::service::call("std_policy/load_policy", srv));
    states_meanwhile.join();
    return srv.response;
  };
  LoadPolicy::Response r = load(dir + "/no_such_policy.ckpt");
  EXPECT_EQ(r.status, LoadPolicy::Response::NOT_FOUND) << r.message;
  r = load(MakePolicy(dir + "/hopper_policy.ckpt", 12, "hopper", 5, 3));
  EXPECT_EQ(r.status, LoadPolicy::Response::INCOMPATIBLE) << r.message;
  EXPECT_NE(r.message.find("trained for robot 'hopper', not 'three_link_arm'"), std::string::npos) << r.message;
  r = load(MakePolicy(dir + "/renamed_policy.ckpt", 13, "three_link_arm", 5, 3,
                      {"shoulder", "elbow", "wrist", "target_y", "target_x"}));
  EXPECT_EQ(r.status, LoadPolicy::Response::INCOMPATIBLE) << r.message;
  EXPECT_NE(r.message.find("its observed joint 3 is 'target_y', the robot file's is 'target_x'"), std::string::npos)
      << r.message;
  const std::string before = diag_value("policy");
  r = load(MakePolicy(dir + "/arm_policy_2.ckpt", 14, "three_link_arm", 5, 3,
                      {"shoulder", "elbow", "wrist", "target_x", "target_y"}));
  EXPECT_EQ(r.status, LoadPolicy::Response::OK) << r.message;
  const size_t after_swap = count();
  publish(1.0, all, q);
  EXPECT_GT(count(), after_swap + 10) << "no commands after the swap";
  ros::WallDuration(1.2).sleep();
  EXPECT_NE(diag_value("policy"), before);
  EXPECT_NE(diag_value("policy").find(r.checksum), std::string::npos) << diag_value("policy");
  // A publisher that loses a joint: the joint's old value is not a fresh state, so within
  // stale_after_s the commands stop, though joint_states keeps arriving.
  publish(0.5, all, q);
  const std::vector<std::string> no_elbow = {"target_y", "wrist", "shoulder", "extra_joint", "target_x"};
  const std::vector<double> q_no_elbow = {0.1, 0.3, -0.2, 5.0, 0.25};
  publish(0.5, no_elbow, q_no_elbow);
  const size_t lost = count();
  publish(0.7, no_elbow, q_no_elbow);
  EXPECT_EQ(count(), lost) << "still commanding with a joint (elbow) no longer heard";
  ros::WallDuration(1.2).sleep();
  EXPECT_NE(diag_value("partial_joint_states"), "0");
  EXPECT_EQ(diag_value("last_partial_joint_state"), "lacks elbow");
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
}

// The same node serves a gym robot in standard mode, on the sim's own joint_states: Hopper
// through its shipped robot file (config/robots/hopper.yaml), the sim taking `command` as its
// action. The extra joint (rootx) is ignored; the commands are within limits and applied.
TEST(StandardPolicy, DrivesAGymRobotOnTheSimsJointStates) {
  const std::string dir = ::testing::TempDir();
  const std::string policy = MakePolicy(dir + "/hopper_std_policy.ckpt", 21, "hopper", 5, 3);
  const std::string robot = std::string(COPYCAT_SOURCE_DIR) + "/config/robots/hopper.yaml";
  ros::NodeHandle nh;
  std::mutex m;
  std::vector<std::vector<double>> commands;
  copycat_imitation::SimStatus status;
  ros::Subscriber cmd_sub = nh.subscribe<std_msgs::Float64MultiArray>(
      "gym/command", 1000, [&](const std_msgs::Float64MultiArray::ConstPtr& c) {
        std::lock_guard<std::mutex> l(m);
        commands.push_back(c->data);
      });
  ros::Subscriber status_sub = nh.subscribe<copycat_imitation::SimStatus>(
      "/gym/gym_sim/status", 10, [&](const copycat_imitation::SimStatus::ConstPtr& st) {
        std::lock_guard<std::mutex> l(m);
        status = *st;
      });
  std::set<std::string> diagnosed;  // both nodes report on /diagnostics
  ros::Subscriber diag_sub = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 10, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& a) {
        std::lock_guard<std::mutex> l(m);
        for (const auto& st : a->status) diagnosed.insert(st.name.substr(st.name.rfind('/') + 1));
      });
  char self[4096] = {0};
  ASSERT_GT(readlink("/proc/self/exe", self, sizeof(self) - 1), 0);
  const std::string bin = std::string(self).substr(0, std::string(self).rfind('/'));
  const auto spawn = [&](const std::vector<std::string>& argv) {
    const pid_t pid = fork();
    if (pid == 0) {
      std::vector<char*> a;
      for (const auto& x : argv) a.push_back(const_cast<char*>(x.c_str()));
      a.push_back(nullptr);
      execv(a[0], a.data());
      _exit(127);
    }
    return pid;
  };
  const pid_t sim = spawn({bin + "/sim_node", "__name:=gym_sim", "__ns:=/gym", "_robot:=hopper", "_mode:=realtime",
                           "_rate_hz:=200", "_publish_tf:=false", "_wait_for_subscribers:=0", "joint_states:=/gym/joint_states",
                           "command:=/gym/command"});
  const pid_t pol = spawn({bin + "/policy_node", "__name:=gym_policy", "_io:=standard", "_robot_config:=" + robot,
                           "_policy:=" + policy, "_rate_hz:=200", "joint_states:=/gym/joint_states",
                           "command:=/gym/command"});
  ASSERT_GT(sim, 0);
  ASSERT_GT(pol, 0);
  const auto count = [&] {
    std::lock_guard<std::mutex> l(m);
    return commands.size();
  };
  for (int i = 0; i < 400 && count() < 200; ++i) ros::WallDuration(0.05).sleep();
  EXPECT_GE(count(), 200u) << "policy_node sent no commands on the sim's joint_states";
  ros::WallDuration(0.5).sleep();
  {
    std::lock_guard<std::mutex> l(m);
    for (const auto& c : commands) {
      ASSERT_EQ(c.size(), 3u);
      for (double x : c) EXPECT_TRUE(std::isfinite(x) && x >= -1 && x <= 1) << x;
    }
    EXPECT_GT(status.steps_total, 100u);
    EXPECT_EQ(status.rejected_actions, 0u) << status.last_error;
  }
  for (int i = 0; i < 60; ++i) {
    {
      std::lock_guard<std::mutex> l(m);
      if (diagnosed.count("gym_sim: sim") && diagnosed.count("gym_policy: policy")) break;
    }
    ros::WallDuration(0.05).sleep();
  }
  {
    std::lock_guard<std::mutex> l(m);
    EXPECT_TRUE(diagnosed.count("gym_sim: sim")) << "no /diagnostics from sim_node";
    EXPECT_TRUE(diagnosed.count("gym_policy: policy")) << "no /diagnostics from policy_node";
  }
  for (pid_t pid : {pol, sim}) {
    kill(pid, SIGINT);
    int st = 0;
    waitpid(pid, &st, 0);
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "graph_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
