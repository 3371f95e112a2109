// sim_node: one robot (core sim::Env) served over topics. See docs/ros.md for the interface.
//
// Lock-step (default): observation k is published, the node waits for the action answering
// step k of this episode, steps, publishes step_info and observation k+1. A wait longer
// than ~action_timeout_s is reported (ROS_WARN, ~status) and the wait goes on: never a
// silent hang, never a made-up action. Real-time: steps at ~rate_hz with the action that
// answered the previous observation; if none arrived in time the tick is counted as missed
// and the last action is held.
//
// Arriving actions are only latched (an inbox with its own small lock, filled in whatever
// thread delivers them: roscpp's network thread, or, in one process, the policy acting
// inside our own observation publish); the stepping thread checks them under the node's
// lock. The time from publishing observation k to the arrival of its action is the loop's
// reaction time, reported on ~status as percentiles.
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/TransformStamped.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Header.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/transform_broadcaster.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "copycat/common/check.h"
#include "copycat/control/action_matcher.h"
#include "copycat/common/options.h"
#include "copycat/common/rng.h"
#include "copycat/sim/env.h"
#include "copycat/sim/urdf_export.h"
#include "copycat_imitation/Reset.h"
#include "copycat_imitation/SimStatus.h"
#include "copycat_ros/conversions.h"
#include "copycat_ros/inline_queue.h"
#include "copycat_ros/node_params.h"
#include "copycat_ros/nodes.h"
#include "copycat_ros/standard_io.h"
#include "copycat_ros/topics.h"

namespace copycat_ros {
namespace {

using copycat::InvalidArgument;
using copycat::StrCat;
namespace sim = copycat::sim;

// Reaction times in 1 us bins up to 20 ms (and one bin above): percentiles since start.
class LatencyHistogram {
 public:
  void Add(double us) {
    const size_t bin = us <= 0 ? 0 : std::min(bins_.size() - 1, static_cast<size_t>(us));
    ++bins_[bin];
    ++count_;
    max_us_ = std::max(max_us_, us);
  }
  double Percentile(double q) const {
    if (count_ == 0) return 0;
    const uint64_t rank = static_cast<uint64_t>(std::ceil(q * count_));
    uint64_t seen = 0;
    for (size_t b = 0; b < bins_.size(); ++b) {
      seen += bins_[b];
      if (seen >= rank) return b + 1.0;  // upper edge of the bin
    }
    return max_us_;
  }
  uint64_t count() const { return count_; }
  double max_us() const { return max_us_; }

 private:
  std::vector<uint64_t> bins_ = std::vector<uint64_t>(20001, 0);
  uint64_t count_ = 0;
  double max_us_ = 0;
};

struct Arrival {  // an action as it arrived
  copycat_imitation::Action::ConstPtr msg;
  std::chrono::steady_clock::time_point at;
  // A standard command (robot files: Float64MultiArray or JointTrajectory, no step number) in
  // place of msg: it answers the current step. `why` is set when it did not decode.
  bool standard = false;
  std::vector<double> command;
  std::string why;
};

class SimNodeImpl : public SimNode {
 public:
  SimNodeImpl(const ros::NodeHandle& nh_in, const ros::NodeHandle& pnh) : pnh_(pnh) {
    NodeParams p(pnh_);
    sim::EnvOptions o;
    o.robot = p.Get<std::string>("robot", "hopper");
    o.model_path = p.Get<std::string>("model", "");
    // Any robot from a robot file (sim/robot_file.h): its joint_states, and commands as
    // ros_control takes them, on `command` (Float64MultiArray) and `joint_trajectory`.
    o.robot_file = p.Get<std::string>("robot_config", "");
    COPYCAT_CHECK_ARG(o.robot_file.empty() || o.model_path.empty(),
                      "~robot_config and ~model exclude each other (the robot file names its model)");
    o.protocol = copycat::EnumFromString<sim::Protocol>(p.Get<std::string>("protocol", "paper"), "~protocol");
    o.clip_actions = p.Get("clip_actions", true);
    const std::string mode = p.Get<std::string>("mode", "lockstep");
    COPYCAT_CHECK_ARG(mode == "lockstep" || mode == "realtime", "~mode is '", mode,
                      "'; expected lockstep or realtime");
    realtime_ = mode == "realtime";
    COPYCAT_CHECK_ARG(!(realtime_ && !p.Get("auto_episodes", true)),
                      "~auto_episodes false (episodes only on ~reset) needs ~mode lockstep");
    rate_hz_ = p.Get("rate_hz", 500.0);
    COPYCAT_CHECK_ARG(rate_hz_ > 0, "~rate_hz is ", rate_hz_, "; expected > 0");
    timeout_s_ = p.Get("action_timeout_s", 1.0);
    max_rate_hz_ = p.Get("max_rate_hz", 0.0);
    COPYCAT_CHECK_ARG(max_rate_hz_ >= 0 && !(realtime_ && max_rate_hz_ > 0), "~max_rate_hz is ", max_rate_hz_,
                      "; expected >= 0, and 0 in realtime mode (~rate_hz sets that rate)");
    seed_ = static_cast<uint64_t>(p.Get("seed", 0));
    publish_tf_ = p.Get("publish_tf", true);
    const std::string tf_links = p.Get<std::string>("tf_links", "all");
    COPYCAT_CHECK_ARG(tf_links == "all" || tf_links == "floating", "~tf_links is '", tf_links,
                      "'; expected all (every URDF link from world) or floating (only the links after a free "
                      "joint, for robot_state_publisher to do the rest)");
    tf_floating_only_ = tf_links == "floating";
    publish_joint_states_ = p.Get("publish_joint_states", true);
    publish_clock_ = p.Get("publish_clock", false);
    COPYCAT_CHECK_ARG(!(realtime_ && publish_clock_),
                      "~publish_clock needs ~mode lockstep (in real time the stamps are wall time)");
    // Every node of a /use_sim_time graph handles every /clock message (rospy ones in Python):
    // at thousands of steps a second that costs the loop a quarter of its rate with one rospy
    // node in the graph (docs/performance.md, "/clock"). So /clock goes out at most this often
    // in wall time, and at every episode's first step; 0: at every step.
    clock_rate_hz_ = p.Get("clock_rate_hz", 100.0);
    COPYCAT_CHECK_ARG(clock_rate_hz_ >= 0, "~clock_rate_hz is ", clock_rate_hz_,
                      "; expected >= 0 (0: /clock at every step)");
    paused_ = p.Get("start_paused", false);
    auto_episodes_ = p.Get("auto_episodes", true);
    action_source_ = p.Get<std::string>("action_source", "");
    max_episodes_ = p.Get("max_episodes", 0);
    status_period_s_ = p.Get("status_period_s", 0.1);
    p.Get("diagnostic_period", 1.0);  // read by diagnostic_updater itself
    wait_for_subscribers_ = p.Get("wait_for_subscribers", 1);
    p.CheckNoUnknown();

    env_ = std::make_unique<sim::Env>(o);
    nu_ = env_->action_dim();
    matcher_ = std::make_unique<copycat::control::ActionMatcher>(nu_, realtime_);
    held_.assign(nu_, 0.0);
    if (o.robot_file.empty()) {
      JointsFromUrdf(o.robot);
    } else {
      robot_file_ = copycat::sim::LoadRobotFile(o.robot_file);
      JointsFromRobotFile();
    }

    ros::NodeHandle nh = nh_in;
    obs_pub_ = nh.advertise<copycat_imitation::Observation>(topics::kObservation, 100);
    full_pub_ = nh.advertise<copycat_imitation::FullState>(topics::kFullState, 100);
    info_pub_ = nh.advertise<copycat_imitation::StepInfo>(topics::kStepInfo, 100);
    joints_pub_ = nh.advertise<sensor_msgs::JointState>(topics::kJointStates, 10);
    episode_start_pub_ = nh.advertise<std_msgs::Header>(topics::kEpisodeStart, 10);
    status_pub_ = pnh_.advertise<copycat_imitation::SimStatus>("status", 10, /*latch=*/true);
    // The same health on /diagnostics (diagnostic_updater), at most every ~diagnostic_period.
    updater_ = std::make_unique<diagnostic_updater::Updater>(nh_in, pnh_);
    updater_->setHardwareID(env_->spec().name);
    updater_->add("sim", this, &SimNodeImpl::Diagnose);
    if (publish_clock_) clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
    // Actions are latched where they arrive (see the top of this file).
    ros::NodeHandle action_nh = nh;
    action_nh.setCallbackQueue(&inline_queue_);
    action_sub_ = action_nh.subscribe(topics::kAction, 100, &SimNodeImpl::OnAction, this,
                                      ros::TransportHints().tcpNoDelay());
    // Commands as ros_control takes them, for every robot: a robot file's in its command order,
    // one of the six's as its action (every actuator, the model's order), so that
    // policy_node ~io:=standard drives either (config/robots/<robot>.yaml for the six).
    command_sub_ = action_nh.subscribe(topics::kCommand, 1, &SimNodeImpl::OnCommand, this,
                                       ros::TransportHints().tcpNoDelay());
    if (!o.robot_file.empty()) {
      layout_ = MakeTrajectoryLayout(robot_file_, *env_->model());
      trajectory_sub_ = action_nh.subscribe(topics::kJointTrajectory, 1, &SimNodeImpl::OnTrajectory, this,
                                            ros::TransportHints().tcpNoDelay());
    }
    reset_srv_ = pnh_.advertiseService("reset", &SimNodeImpl::OnReset, this);
    pause_srv_ = pnh_.advertiseService("pause", &SimNodeImpl::OnPause, this);
    step_srv_ = pnh_.advertiseService("step", &SimNodeImpl::OnStep, this);
    mode_ = mode;
  }

  void Stop() override {
    stop_ = true;
    inbox_cv_.notify_all();
  }

  void Run(bool standalone) override {
    // Start only when the graph is there: the first observation must not go unheard.
    for (int n = 0; Running(); ++n) {
      const int subs = static_cast<int>(obs_pub_.getNumSubscribers() + full_pub_.getNumSubscribers() +
                                        (trajectory_sub_ ? joints_pub_.getNumSubscribers() : 0));
      const int actors = static_cast<int>(action_sub_.getNumPublishers() + command_sub_.getNumPublishers() +
                                          trajectory_sub_.getNumPublishers());
      if (subs >= wait_for_subscribers_ && (realtime_ || actors > 0)) break;
      if (n % 20 == 19) {
        ROS_WARN(
            "sim_node: waiting for %d observation/full_state subscriber(s) (have %d) and an action publisher",
            wait_for_subscribers_, subs);
      }
      ros::WallDuration(0.05).sleep();
    }
    // Started paused (~start_paused): the first observation waits for ~pause false, so a
    // client that unpauses once all its connections are up hears the run from step 0.
    std::unique_ptr<ros::AsyncSpinner> spinner;  // services (a nodelet's manager spins them)
    if (standalone) {
      spinner = std::make_unique<ros::AsyncSpinner>(1);
      spinner->start();
    }
    // A client-driven sim (~auto_episodes false) starts nothing: every episode comes from
    // ~reset. Otherwise episode 0 starts at the unpause, unless a ~reset already started one
    // while paused (that episode, with the client's seed, is the first).
    while (Running() && auto_episodes_) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!paused_) {
          if (!episode_active_) StartEpisode(copycat::MixSeed(seed_, 0));
          break;
        }
      }
      ros::WallDuration(0.01).sleep();
    }
    if (realtime_) {
      RunRealtime();
    } else {
      RunLockstep();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    PublishStatus();
    if (standalone) ros::shutdown();
  }

 private:
  void JointsFromUrdf(const std::string& robot) {
    const mjModel* m = env_->model();
    const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(sim::ExportUrdf(*m, robot));
    COPYCAT_CHECK_ARG(urdf != nullptr, "the URDF generated for '", robot, "' does not parse");
    std::vector<std::pair<int, std::string>> joints;
    for (const auto& j : urdf->joints_) {
      if (j.second->type == urdf::Joint::FIXED || j.second->type == urdf::Joint::FLOATING) continue;
      const int id = mj_name2id(m, mjOBJ_JOINT, j.first.c_str());
      COPYCAT_CHECK_ARG(id >= 0, "URDF joint '", j.first, "' is not a joint of the MuJoCo model");
      joints.emplace_back(id, j.first);
    }
    std::sort(joints.begin(), joints.end());
    for (const auto& j : joints) {
      joint_names_.push_back(j.second);
      joint_qpos_.push_back(m->jnt_qposadr[j.first]);
    }
  }

  // The observed joints first, in the file's order, then every other hinge and slide joint of
  // the model (as a robot's driver publishes all of them: robot_state_publisher needs them).
  void JointsFromRobotFile() {
    const mjModel* m = env_->model();
    std::vector<std::string> names = robot_file_.observe;
    for (const std::string& j : sim::ObservableJoints(*m)) {
      if (std::find(names.begin(), names.end(), j) == names.end()) names.push_back(j);
    }
    for (const std::string& j : names) {
      const int id = mj_name2id(m, mjOBJ_JOINT, j.c_str());
      joint_names_.push_back(j);
      joint_qpos_.push_back(m->jnt_qposadr[id]);
      joint_dof_.push_back(m->jnt_dofadr[id]);
    }
  }

  // --- callbacks --------------------------------------------------------------------
  // Any thread, possibly inside our own PublishObservation (mutex_ held): the inbox only.
  void OnAction(const copycat_imitation::Action::ConstPtr& msg) {
    Arrival a;
    a.msg = msg;
    a.at = std::chrono::steady_clock::now();
    Deliver(std::move(a));
  }
  void Deliver(Arrival a) {
    {
      std::lock_guard<std::mutex> lock(inbox_mutex_);
      inbox_.push_back(std::move(a));
    }
    inbox_cv_.notify_one();
  }
  void OnCommand(const std_msgs::Float64MultiArray::ConstPtr& msg) {
    Arrival a;
    a.at = std::chrono::steady_clock::now();
    a.standard = true;
    if (!CommandFromArray(*msg, static_cast<size_t>(nu_), &a.command, &a.why)) a.why = "command: " + a.why;
    Deliver(std::move(a));
  }
  void OnTrajectory(const trajectory_msgs::JointTrajectory::ConstPtr& msg) {
    Arrival a;
    a.at = std::chrono::steady_clock::now();
    a.standard = true;
    if (!CommandFromTrajectory(*msg, layout_, &a.command, &a.why)) a.why = "joint_trajectory: " + a.why;
    Deliver(std::move(a));
  }

  bool Running() const { return ros::ok() && !stop_; }

  // Service callbacks take mutex_ through this, and the lock-step loop lets them in between
  // steps: in one process its next action is there at once, so it would re-take the lock
  // forever (std::mutex is not fair).
  std::unique_lock<std::mutex> ServiceLock() {
    ++services_waiting_;
    std::unique_lock<std::mutex> lock(mutex_);
    --services_waiting_;
    return lock;
  }
  void LetServicesIn(std::unique_lock<std::mutex>& lock) {
    if (services_waiting_ == 0) return;
    lock.unlock();
    while (services_waiting_ > 0) std::this_thread::yield();
    lock.lock();
  }

  // Stepping thread, under mutex_: checks the latched actions in arrival order.
  void TakeInbox() {
    {
      std::lock_guard<std::mutex> lock(inbox_mutex_);
      taken_.swap(inbox_);
    }
    for (const Arrival& a : taken_) ProcessAction(a);
    taken_.clear();
  }

  void ProcessAction(const Arrival& arrival) {
    std::string why = arrival.why;
    copycat::control::ActionVerdict v;
    if (arrival.standard) {  // no step number: it answers the current step (lock-step), or the next tick
      if (!why.empty()) {
        Reject(why);
        return;
      }
      v = matcher_->Unnumbered(arrival.command, &why);
    } else {
      const copycat_imitation::Action::ConstPtr& msg = arrival.msg;
      if (!action_source_.empty() && msg->source != action_source_) {
        // Two publishers on one action topic (an expert_node beside a client): the other one's
        // actions get a defined answer, a counted refusal, instead of racing the client's.
        Reject(StrCat("action for episode ", msg->episode, " step ", msg->step, " comes from '", msg->source,
                      "'; this sim takes ~action_source '", action_source_, "' only"));
        return;
      }
      v = matcher_->Numbered(msg->episode, msg->step, msg->action, env_->spec().name, &why);
    }
    switch (v) {
      case copycat::control::ActionVerdict::kRefused:
        Reject(why);
        break;
      case copycat::control::ActionVerdict::kDuplicate:
        ++status_.duplicate_actions;
        break;
      case copycat::control::ActionVerdict::kTaken:
        latency_.Add(std::chrono::duration<double, std::micro>(arrival.at - observed_at_).count());
        break;
    }
  }


  bool OnReset(copycat_imitation::Reset::Request& req, copycat_imitation::Reset::Response& res) {
    auto lock = ServiceLock();
    if (started_any_) ++episode_;  // the run's first episode is episode 0, however it starts
    StartEpisode(req.use_seed ? req.seed : copycat::MixSeed(seed_, episode_));
    res.ok = true;
    res.episode = episode_;
    res.step = step_;  // of the first observation, already published
    res.message = StrCat("episode ", episode_, " started", paused_ ? " (paused)" : "");
    return true;
  }

  bool OnPause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
    {
      auto lock = ServiceLock();
      paused_ = req.data;
      step_budget_ = 0;
      res.success = true;
      res.message = paused_ ? "paused" : "running";
      PublishStatus();
    }
    inbox_cv_.notify_all();
    return true;
  }

  bool OnStep(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    auto lock = ServiceLock();
    if (!paused_) {
      res.success = false;
      res.message = "~step works while paused only (call ~pause true first)";
      return true;
    }
    ++step_budget_;
    res.success = true;
    res.message = realtime_ ? "one step at the next tick" : "one step when the action for it arrives";
    inbox_cv_.notify_all();
    return true;
  }

  // --- stepping (main thread, under mutex_) ----------------------------------------------
  void Reject(const std::string& why) {
    ++status_.rejected_actions;
    status_.last_error = last_rejection_ = why;
    COPYCAT_WALL_THROTTLE(WARN, 1.0, "sim_node: rejected %s", why.c_str());
    PublishStatus();
  }

  bool MayStep() const { return !paused_ || step_budget_ > 0; }

  void StartEpisode(uint64_t seed) {
    env_->Reset(seed);
    step_ = 0;
    matcher_->Await(episode_, step_);
    matcher_->Clear();
    episode_active_ = started_any_ = true;
    PublishObservation();
  }

  // Steps with `a`; returns false when the node should stop (~max_episodes).
  bool StepWith(const std::vector<double>& a) {
    if (paused_ && step_budget_ > 0) --step_budget_;
    const sim::StepResult r = env_->Step(a);
    ++status_.steps_total;
    matcher_->Clear();
    held_ = a;
    const ros::Time stamp = SimTime();
    info_pub_.publish(StepInfoMsg(episode_, step_ + 1, r.reward, r.terminated, r.truncated, stamp));
    if (r.done()) {
      if (max_episodes_ > 0 && static_cast<int>(episode_) + 1 >= max_episodes_) return false;
      if (auto_episodes_) {
        ++episode_;
        StartEpisode(copycat::MixSeed(seed_, episode_));
      } else {
        episode_active_ = false;  // the client's next ~reset starts the next one
      }
    } else {
      ++step_;
      matcher_->Await(episode_, step_);
      PublishObservation();
    }
    if (paused_) PublishStatus();  // single steps: report each one
    return true;
  }

  // The stamp of everything published: in lock-step the simulated time (what /clock carries
  // for use_sim_time), in real time the wall clock.
  ros::Time SimTime() const {
    if (realtime_) return ros::Time::now();
    return ros::Time(static_cast<double>(status_.steps_total) * env_->timing().dt_s + 1e-9);
  }

  void PublishObservation() {
    const ros::Time stamp = SimTime();
    if (publish_clock_) {
      const auto now = std::chrono::steady_clock::now();
      if (clock_rate_hz_ <= 0 || step_ == 0 ||
          std::chrono::duration<double>(now - clock_at_).count() >= 1.0 / clock_rate_hz_) {
        rosgraph_msgs::Clock c;
        c.clock = stamp;
        clock_pub_.publish(c);
        clock_at_ = now;
      }
    }
    full_pub_.publish(FullStateMsg(episode_, step_, env_->Observe(sim::ObsMode::kFull), stamp));
    if (step_ == 0) {  // stamped as the episode's first state: where a recording's import cuts
      std_msgs::Header h;
      h.seq = episode_;
      h.stamp = stamp;
      episode_start_pub_.publish(h);
    }
    if (publish_joint_states_) {
      sensor_msgs::JointState js;
      js.header.stamp = stamp;
      js.name = joint_names_;
      for (int adr : joint_qpos_) js.position.push_back(env_->data()->qpos[adr]);
      for (int adr : joint_dof_) {  // a robot file's joints: velocity and actuator effort too
        js.velocity.push_back(env_->data()->qvel[adr]);
        js.effort.push_back(env_->data()->qfrc_actuator[adr]);
      }
      joints_pub_.publish(js);
    }
    if (publish_tf_) PublishTf(stamp);
    observed_at_ = std::chrono::steady_clock::now();
    // Published as a shared pointer: a subscriber in this process (a policy nodelet) gets it
    // inside this call; roscpp delivers a message published by value only from its network
    // thread, even in-process.
    obs_pub_.publish(boost::make_shared<copycat_imitation::Observation>(
        ObservationMsg(episode_, step_, env_->Observe(sim::ObsMode::kPositions), stamp)));
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_status_).count() >= status_period_s_) PublishStatus();
  }

  // Every URDF link from world, the joints' virtual links included, so robot_description
  // resolves on tf; or (~tf_links floating) only the links robot_state_publisher cannot make.
  void PublishTf(const ros::Time& stamp) {
    std::vector<sim::ParentedPose> poses;
    if (tf_floating_only_) {
      poses = sim::FloatingLinkPoses(*env_->model(), *env_->data());
      if (poses.empty()) return;
    } else {
      for (const sim::LinkPose& link : sim::UrdfLinkPoses(*env_->model(), *env_->data())) {
        poses.push_back({"world", link});
      }
    }
    std::vector<geometry_msgs::TransformStamped> tfs;
    for (const auto& [parent, link] : poses) {
      geometry_msgs::TransformStamped t;
      t.header.stamp = stamp;
      t.header.frame_id = parent;
      t.child_frame_id = link.name;
      t.transform.translation.x = link.pos[0];
      t.transform.translation.y = link.pos[1];
      t.transform.translation.z = link.pos[2];
      t.transform.rotation.w = link.quat[0];
      t.transform.rotation.x = link.quat[1];
      t.transform.rotation.y = link.quat[2];
      t.transform.rotation.z = link.quat[3];
      tfs.push_back(t);
    }
    tf_.sendTransform(tfs);
  }

  void PublishStatus() {
    status_.header.stamp = SimTime();
    status_.mode = mode_;
    status_.paused = paused_;
    status_.episode = episode_;
    status_.step = step_;
    status_.reaction_samples = latency_.count();
    status_.reaction_p50_us = latency_.Percentile(0.5);
    status_.reaction_p99_us = latency_.Percentile(0.99);
    status_.reaction_max_us = latency_.max_us();
    status_pub_.publish(status_);
    last_status_ = std::chrono::steady_clock::now();
    updater_->update();  // rate-limited by diagnostic_updater; Diagnose runs here, under mutex_
  }

  void Diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
    const bool refusing = status_.rejected_actions > reported_rejected_ || status_.action_timeouts > reported_timeouts_;
    reported_rejected_ = status_.rejected_actions;
    reported_timeouts_ = status_.action_timeouts;
    if (refusing) {
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "refusing actions or waiting for them: " + status_.last_error);
    } else {
      s.summary(diagnostic_msgs::DiagnosticStatus::OK, paused_ ? "paused" : "stepping");
    }
    s.add("mode", status_.mode);
    s.add("episode", status_.episode);
    s.add("step", status_.step);
    s.add("steps_total", status_.steps_total);
    s.add("missed_ticks", status_.missed_ticks);
    s.add("overruns", status_.overruns);
    s.add("duplicate_actions", status_.duplicate_actions);
    s.add("rejected_actions", status_.rejected_actions);
    s.add("action_timeouts", status_.action_timeouts);
    s.add("reaction_p50_us", status_.reaction_p50_us);
    s.add("reaction_p99_us", status_.reaction_p99_us);
    s.add("last_error", status_.last_error);
  }

  void RunLockstep() {
    std::unique_lock<std::mutex> lock(mutex_);
    auto waited_since = std::chrono::steady_clock::now();
    auto rejected_before = status_.rejected_actions;  // to tell "none came" from "all refused"
    const auto restart_wait = [&] {
      waited_since = std::chrono::steady_clock::now();
      rejected_before = status_.rejected_actions;
    };
    while (Running()) {
      TakeInbox();
      if (matcher_->has_action() && episode_active_ && MayStep()) {
        // ~max_rate_hz: no faster than that, so a recorder that cannot push back (rosbag
        // record's subscriber queue holds 100 messages per topic) keeps up.
        if (max_rate_hz_ > 0) {
          const auto now = std::chrono::steady_clock::now();
          if (now < next_step_at_) {
            lock.unlock();
            std::this_thread::sleep_until(next_step_at_);
            lock.lock();
            continue;
          }
          next_step_at_ = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>(1.0 / max_rate_hz_));
        }
        const std::vector<double> a = matcher_->action();
        if (!StepWith(a)) break;
        restart_wait();
        LetServicesIn(lock);
        continue;
      }
      lock.unlock();
      {
        std::unique_lock<std::mutex> inbox(inbox_mutex_);
        inbox_cv_.wait_for(inbox, std::chrono::milliseconds(matcher_->has_action() ? 5 : 50),
                           [&] { return !inbox_.empty() || stop_; });
      }
      lock.lock();
      const double waited =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - waited_since).count();
      if (!paused_ && episode_active_ && !matcher_->has_action() && timeout_s_ > 0 && waited > timeout_s_) {
        ++status_.action_timeouts;
        const auto refused = status_.rejected_actions - rejected_before;
        status_.last_error =
            refused > 0 ? StrCat("no valid action for episode ", episode_, " step ", step_, " after ", timeout_s_,
                                 " s: ", refused, " refused (the last: ", last_rejection_, "); still waiting on '",
                                 action_sub_.getTopic(), "'")
                        : StrCat("no action for episode ", episode_, " step ", step_, " after ", timeout_s_,
                                 " s (still waiting on '", action_sub_.getTopic(), "')");
        ROS_WARN("sim_node: %s", status_.last_error.c_str());
        PublishObservation();  // again, in case it went unheard (actions are matched by step)
        PublishStatus();
        restart_wait();
      }
      if (paused_ || !episode_active_) restart_wait();
    }
  }

  void RunRealtime() {
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / rate_hz_));
    auto next = std::chrono::steady_clock::now() + period;
    while (Running()) {
      std::this_thread::sleep_until(next);
      next += period;
      std::lock_guard<std::mutex> lock(mutex_);
      // Woke a whole period late (this node was not scheduled): start the tick grid again
      // from now instead of bursting through the missed ticks with no time for the policy.
      const auto now = std::chrono::steady_clock::now();
      if (now > next) {
        ++status_.overruns;
        next = now + period;
      }
      TakeInbox();
      if (!MayStep()) continue;
      if (!matcher_->has_action()) ++status_.missed_ticks;
      const std::vector<double> a = matcher_->has_action() ? matcher_->action() : held_;
      if (!StepWith(a)) break;
    }
  }

  ros::NodeHandle pnh_;
  std::unique_ptr<sim::Env> env_;
  int nu_ = 0;
  bool tf_floating_only_ = false;
  bool realtime_ = false, publish_tf_ = true, publish_joint_states_ = true, publish_clock_ = false;
  double rate_hz_ = 500, timeout_s_ = 1, status_period_s_ = 0.1, max_rate_hz_ = 0;
  std::chrono::steady_clock::time_point next_step_at_{};
  uint64_t seed_ = 0;
  int max_episodes_ = 0, wait_for_subscribers_ = 1;
  std::string mode_;
  std::vector<std::string> joint_names_;
  std::vector<int> joint_qpos_, joint_dof_;
  copycat::sim::RobotFile robot_file_;  // with ~robot_config
  TrajectoryLayout layout_;

  std::mutex mutex_;
  bool paused_ = false;
  bool auto_episodes_ = true;    // false: episodes start only on ~reset (a client drives the run)
  bool episode_active_ = false;  // an episode is running (its observation is out)
  bool started_any_ = false;
  std::string action_source_;  // non-empty: only actions whose `source` is this are taken
  int step_budget_ = 0;
  uint32_t episode_ = 0, step_ = 0;
  std::unique_ptr<copycat::control::ActionMatcher> matcher_;  // the lock-step matching (control/)
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  uint64_t reported_rejected_ = 0, reported_timeouts_ = 0;
  std::vector<double> held_;
  copycat_imitation::SimStatus status_;
  std::chrono::steady_clock::time_point last_status_{};
  std::string last_rejection_;
  double clock_rate_hz_ = 100;
  std::chrono::steady_clock::time_point clock_at_{};

  ros::Publisher obs_pub_, full_pub_, info_pub_, joints_pub_, episode_start_pub_, status_pub_, clock_pub_;
  std::mutex inbox_mutex_;  // after mutex_ when both are taken
  std::condition_variable inbox_cv_;
  std::vector<Arrival> inbox_, taken_;
  std::atomic<bool> stop_{false};
  std::atomic<int> services_waiting_{0};
  std::chrono::steady_clock::time_point observed_at_{};
  LatencyHistogram latency_;

  InlineCallbackQueue inline_queue_;
  ros::Subscriber action_sub_, command_sub_, trajectory_sub_;
  ros::ServiceServer reset_srv_, pause_srv_, step_srv_;
  tf2_ros::TransformBroadcaster tf_;
};

}  // namespace

std::unique_ptr<SimNode> SimNode::Create(const ros::NodeHandle& nh, const ros::NodeHandle& pnh) {
  return std::make_unique<SimNodeImpl>(nh, pnh);
}

}  // namespace copycat_ros
