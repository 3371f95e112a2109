// policy_node ~io:=standard: a policy in a ros_control loop (issue 39). It reads
// sensor_msgs/JointState on `joint_states` into a control::JointStateBuffer (by name), builds
// the history window from the stamps at each tick of the robot file's control period, and
// sends the policy's command through a control::CommandGuard (limits, max change, the
// stale-state watchdog, the e-stop on `estop`, never a non-finite value) as
// std_msgs/Float64MultiArray on `command` or trajectory_msgs/JointTrajectory on
// `joint_trajectory` (~command_type). Its health goes to /diagnostics through
// diagnostic_updater (once a second, ~diagnostic_period). ~load_policy swaps in another
// checkpoint for the same robot file: loaded and checked (joints, commands, sizes, a finite
// action on the current window) outside the tick, switched between two ticks; on any failure
// the policy in control keeps it.
#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/callback_queue.h>
#include <std_msgs/Bool.h>

#include <algorithm>
#include <chrono>
#include <mutex>

#include "copycat/common/check.h"
#include "copycat/control/command_guard.h"
#include "copycat/control/joint_state_buffer.h"
#include "copycat/il/policy.h"
#include "copycat/sim/robot_file.h"
#include "copycat_ros/node_params.h"
#include "copycat_ros/nodes.h"
#include "copycat_ros/policy_loading.h"
#include "copycat_ros/standard_io.h"
#include "copycat_ros/topics.h"

namespace copycat_ros {
namespace {

using copycat::StrCat;
using Srv = copycat_imitation::LoadPolicy;

class StandardPolicyNode : public PolicyNode {
 public:
  StandardPolicyNode(ros::NodeHandle nh, const ros::NodeHandle& pnh) : pnh_(pnh) {
    NodeParams p(pnh_);
    p.Get<std::string>("io", "standard");
    const std::string policy = p.Get<std::string>("policy", "");
    const std::string robot_config = p.Get<std::string>("robot_config", "");
    const std::string command_type = p.Get<std::string>("command_type", "array");
    double rate_hz = p.Get("rate_hz", 0.0);
    const double stale_after_s = p.Get("stale_after_s", 0.1);
    const double max_delta = p.Get("max_delta", 0.0);
    p.Get("diagnostic_period", 1.0);  // read by diagnostic_updater itself
    const auto on_stale = copycat::EnumFromString<copycat::control::OnStale>(
        p.Get<std::string>("on_stale", "stop"), "~on_stale");
    p.CheckNoUnknown();
    COPYCAT_CHECK_ARG(!robot_config.empty(), "~io standard needs ~robot_config (the robot file)");
    COPYCAT_CHECK_ARG(!policy.empty(), "~io standard needs ~policy (a checkpoint trained for that robot)");
    COPYCAT_CHECK_ARG(command_type == "array" || command_type == "trajectory", "~command_type is '",
                      command_type, "'; expected array (Float64MultiArray) or trajectory (JointTrajectory)");
    robot_ = copycat::sim::LoadRobotFile(robot_config);
    robot_config_ = robot_config;
    const copycat::sim::UniqueMjModel model = copycat::sim::LoadMjModel(robot_.ModelPath());
    layout_ = MakeTrajectoryLayout(robot_, *model);
    COPYCAT_CHECK_ARG(robot_.observe_velocities.empty(),
                      "~io standard: observe_velocities is not served yet (joint positions only, the paper's "
                      "setting)");
    Srv::Response res;
    LoadedPolicy loaded;
    LoadPolicyCheckpoint(policy, &res, &loaded);
    if (res.status == Srv::Response::OK) CheckFits(policy, *loaded.policy, &res);
    COPYCAT_CHECK_ARG(res.status == Srv::Response::OK, "~policy: ", res.message);
    current_ = std::move(loaded);
    const copycat::il::PolicyInfo& info = current_.policy->info();
    const double period = copycat::sim::ControlPeriod(robot_, *model);
    if (rate_hz <= 0) rate_hz = 1.0 / period;
    period_s_ = 1.0 / rate_hz;
    copycat::control::GuardOptions g = copycat::control::GuardOptionsFor(robot_);
    g.stale_after_s = stale_after_s;
    g.max_delta = max_delta;
    g.on_stale = on_stale;
    guard_ = std::make_unique<copycat::control::CommandGuard>(g);
    // A window of history periods, with a period's slack, and at least a second (what a
    // policy swapped in later may look back).
    keep_s_ = std::max(1.0, (info.history + 1) * period_s_);
    buffer_ = std::make_unique<copycat::control::JointStateBuffer>(robot_.observe, keep_s_);
    trajectory_ = command_type == "trajectory";
    if (trajectory_) {
      trajectory_pub_ = nh.advertise<trajectory_msgs::JointTrajectory>(topics::kJointTrajectory, 1);
    } else {
      command_pub_ = nh.advertise<std_msgs::Float64MultiArray>(topics::kCommand, 1);
    }
    updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh_);
    updater_->setHardwareID(robot_.name);
    updater_->add("policy", this, &StandardPolicyNode::Diagnose);
    state_sub_ = nh.subscribe(topics::kJointStates, 100, &StandardPolicyNode::OnState, this,
                              ros::TransportHints().tcpNoDelay());
    estop_sub_ = nh.subscribe("estop", 1, &StandardPolicyNode::OnEstop, this);
    tick_ = nh.createWallTimer(ros::WallDuration(period_s_), &StandardPolicyNode::OnTick, this);
    diagnostics_timer_ = nh.createWallTimer(ros::WallDuration(0.1), &StandardPolicyNode::OnDiagnostics, this);
    // The service in a thread of its own: loading a checkpoint never delays a tick.
    ros::NodeHandle srv_nh = pnh_;
    srv_nh.setCallbackQueue(&service_queue_);
    srv_ = srv_nh.advertiseService("load_policy", &StandardPolicyNode::OnLoad, this);
    service_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &service_queue_);
    service_spinner_->start();
    ROS_INFO("policy_node: %s (%s) on robot file %s at %.1f Hz, %s commands", policy.c_str(),
             info.method.c_str(), robot_config.c_str(), rate_hz,
             trajectory_ ? "JointTrajectory" : "Float64MultiArray");
  }

 private:
  void OnState(const sensor_msgs::JointState::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string why;
    if (!AddJointState(*msg, ros::Time::now().toSec(), buffer_.get(), &why)) {
      ++refused_states_;
      last_refusal_ = why;
      COPYCAT_WALL_THROTTLE(WARN, 1.0, "policy_node: joint_states refused: %s", why.c_str());
      return;
    }
    // A message that lacks an observed joint does not freshen it: counted, named, and if that
    // joint stays unheard the watchdog trips (messages of several publishers are merged).
    std::string lacking;
    for (const std::string& j : buffer_->joints()) {
      if (std::find(msg->name.begin(), msg->name.end(), j) == msg->name.end()) {
        lacking += (lacking.empty() ? "" : ", ") + j;
      }
    }
    if (!lacking.empty()) {
      ++partial_states_;
      last_partial_ = "lacks " + lacking;
      COPYCAT_WALL_THROTTLE(WARN, 1.0, "policy_node: joint_states message lacks observed joint(s) %s",
                            lacking.c_str());
    }
    if (buffer_->complete()) guard_->StateReceived(buffer_->fresh_stamp());
  }

  void OnEstop(const std_msgs::Bool::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    guard_->SetEstop(msg->data);
    ROS_WARN("policy_node: e-stop %s", msg->data ? "engaged: not commanding" : "released");
  }

  void OnTick(const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    const double now = ros::Time::now().toSec();
    const double* proposal = nullptr;
    std::vector<double> command;
    if (!buffer_->complete()) {
      COPYCAT_WALL_THROTTLE(WARN, 1.0, "policy_node: joint_states lack joint(s) %s; not commanding",
                            buffer_->Missing().c_str());
    } else if (Window(current_.policy->info(), now, &window_)) {
      const copycat::nn::Mat& a = current_.policy->Act(window_);
      command.resize(static_cast<size_t>(a.rows()));
      for (Eigen::Index i = 0; i < a.rows(); ++i) command[static_cast<size_t>(i)] = a(i, 0);
      proposal = command.data();
    }
    const uint64_t trips = guard_->health().watchdog_trips;
    const copycat::control::GuardDecision d = guard_->Tick(now, proposal);
    if (guard_->health().watchdog_trips > trips) {
      ROS_WARN("policy_node: %s (the stalest joint: %s)", guard_->health().last_event.c_str(),
               buffer_->Stalest().c_str());
    }
    if (!d.send) return;
    if (trajectory_) {
      trajectory_pub_.publish(CommandTrajectoryMsg(layout_, d.command, 2 * period_s_, ros::Time(0)));
    } else {
      command_pub_.publish(CommandArrayMsg(d.command));
    }
    // From the newest state the command used to its publication.
    latency_s_ = ros::Time::now().toSec() - buffer_->latest_stamp();
    max_latency_s_ = std::max(max_latency_s_, latency_s_);
  }

  // The window of a policy of `info` at `now` from the buffer, as the network takes it; false if
  // the oldest observation is not held yet.
  bool Window(const copycat::il::PolicyInfo& info, double now, copycat::nn::Mat* out) {
    scratch_.resize(static_cast<size_t>(info.input_dim()));
    if (!buffer_->Window(now, period_s_, info.history, scratch_.data())) return false;
    out->resize(info.input_dim(), 1);
    for (size_t i = 0; i < scratch_.size(); ++i) (*out)(static_cast<Eigen::Index>(i), 0) = static_cast<float>(scratch_[i]);
    return true;
  }

  // INCOMPATIBLE in `res` for a policy that cannot drive this robot file's robot, or one whose
  // history reaches further back than the buffer keeps.
  void CheckFits(const std::string& path, const copycat::il::Policy& p, Srv::Response* res) const {
    std::string why = copycat::il::RobotFileMismatch(p.info(), robot_);
    if (why.empty() && keep_s_ > 0 && (p.info().history + 1) * period_s_ > keep_s_) {
      why = StrCat("its history of ", p.info().history, " observations reaches back further than the ", keep_s_,
                   " s this node keeps");
    }
    if (why.empty()) return;
    res->status = Srv::Response::INCOMPATIBLE;
    res->message = StrCat("'", path, "' cannot drive the robot of '", robot_config_, "': ", why);
  }

  bool OnLoad(Srv::Request& req, Srv::Response& res) {
    std::lock_guard<std::mutex> one_at_a_time(load_mutex_);
    LoadedPolicy candidate;
    LoadPolicyCheckpoint(req.path, &res, &candidate);
    if (res.status == Srv::Response::OK) CheckFits(req.path, *candidate.policy, &res);
    if (res.status == Srv::Response::OK) {
      // The probe: the candidate's action on the current window (zeros before any state).
      copycat::nn::Mat window = copycat::nn::Mat::Zero(candidate.policy->info().input_dim(), 1);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (buffer_->complete() && !Window(candidate.policy->info(), ros::Time::now().toSec(), &window)) {
          window.setZero();
        }
      }
      ProbePolicy(req.path, *candidate.policy, window, &res);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (res.status == Srv::Response::OK) {
      current_ = std::move(candidate);  // between two ticks: the next one acts with it
      res.message = StrCat("'", req.path, "' in control");
      ROS_INFO("policy_node: %s policy %s in control", current_.policy->info().method.c_str(),
               current_.checksum.c_str());
    } else {
      ROS_WARN("policy_node: load_policy: %s", res.message.c_str());
    }
    res.checksum = current_.checksum;
    return true;
  }

  void OnDiagnostics(const ros::WallTimerEvent&) { updater_->update(); }  // at ~diagnostic_period

  void Diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
    std::lock_guard<std::mutex> lock(mutex_);
    const copycat::control::GuardHealth& h = guard_->health();
    if (h.estop) {
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "e-stop engaged: not commanding");
    } else if (h.stale) {
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "stale joint_states: not commanding");
    } else {
      s.summary(diagnostic_msgs::DiagnosticStatus::OK, "commanding");
    }
    s.add("policy", current_.checksum + " (" + current_.policy->info().method + ")");
    s.add("rate_hz", 1.0 / period_s_);
    s.add("ticks", h.ticks);
    s.add("commands_sent", h.sent);
    s.add("state_age_s", h.state_age_s);
    s.add("reaction_latency_s", latency_s_);
    s.add("max_reaction_latency_s", max_latency_s_);
    s.add("clamped", h.clamped);
    s.add("rate_limited", h.rate_limited);
    s.add("refused_nonfinite_commands", h.refused_nonfinite);
    s.add("refused_joint_states", refused_states_);
    s.add("watchdog_trips", h.watchdog_trips);
    s.add("last_event", h.last_event);
    s.add("last_refused_joint_state", last_refusal_);
    s.add("partial_joint_states", partial_states_);
    s.add("last_partial_joint_state", last_partial_);
    max_latency_s_ = 0;
  }

  ros::NodeHandle pnh_;
  copycat::sim::RobotFile robot_;
  TrajectoryLayout layout_;
  std::string robot_config_;
  LoadedPolicy current_;
  std::unique_ptr<copycat::control::CommandGuard> guard_;
  std::unique_ptr<copycat::control::JointStateBuffer> buffer_;
  copycat::nn::Mat window_;
  std::vector<double> scratch_;
  double period_s_ = 0.01, keep_s_ = 0;
  double latency_s_ = 0, max_latency_s_ = 0;
  bool trajectory_ = false;
  uint64_t refused_states_ = 0, partial_states_ = 0;
  std::string last_refusal_, last_partial_;
  std::mutex mutex_, load_mutex_;
  ros::Publisher command_pub_, trajectory_pub_;
  ros::Subscriber state_sub_, estop_sub_;
  ros::WallTimer tick_, diagnostics_timer_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::CallbackQueue service_queue_;
  ros::ServiceServer srv_;
  std::unique_ptr<ros::AsyncSpinner> service_spinner_;
};

}  // namespace

std::unique_ptr<PolicyNode> MakeStandardPolicyNode(const ros::NodeHandle& nh, const ros::NodeHandle& pnh) {
  return std::make_unique<StandardPolicyNode>(nh, pnh);
}

}  // namespace copycat_ros
