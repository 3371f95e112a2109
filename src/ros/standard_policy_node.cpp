// policy_node ~io:=standard: a policy in a ros_control loop (issue 39). It reads
// sensor_msgs/JointState on `joint_states` into a control::JointStateBuffer (by name), builds
// the history window from the stamps at each tick of the robot file's control period, and
// sends the policy's command through a control::CommandGuard (limits, max change, the
// stale-state watchdog, the e-stop on `estop`, never a non-finite value) as
// std_msgs/Float64MultiArray on `command` or trajectory_msgs/JointTrajectory on
// `joint_trajectory` (~command_type). Its health goes to /diagnostics once a second.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <std_msgs/Bool.h>

#include <mutex>

#include "copycat/common/check.h"
#include "copycat/control/command_guard.h"
#include "copycat/control/joint_state_buffer.h"
#include "copycat/il/policy.h"
#include "copycat/sim/robot_file.h"
#include "copycat_ros/node_params.h"
#include "copycat_ros/nodes.h"
#include "copycat_ros/standard_io.h"
#include "copycat_ros/topics.h"

namespace copycat_ros {
namespace {

using copycat::StrCat;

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
    const auto on_stale = copycat::EnumFromString<copycat::control::OnStale>(
        p.Get<std::string>("on_stale", "stop"), "~on_stale");
    p.CheckNoUnknown();
    COPYCAT_CHECK_ARG(!robot_config.empty(), "~io standard needs ~robot_config (the robot file)");
    COPYCAT_CHECK_ARG(!policy.empty(), "~io standard needs ~policy (a checkpoint trained for that robot)");
    COPYCAT_CHECK_ARG(command_type == "array" || command_type == "trajectory", "~command_type is '",
                      command_type, "'; expected array (Float64MultiArray) or trajectory (JointTrajectory)");
    robot_ = copycat::sim::LoadRobotFile(robot_config);
    const copycat::sim::UniqueMjModel model = copycat::sim::LoadMjModel(robot_.ModelPath());
    layout_ = MakeTrajectoryLayout(robot_, *model);
    policy_ = copycat::il::Policy::Load(policy);
    const copycat::il::PolicyInfo& info = policy_->info();
    const int obs = static_cast<int>(robot_.observe.size() + robot_.observe_velocities.size());
    const int act = static_cast<int>(robot_.command.size());
    COPYCAT_CHECK_ARG(info.robot == robot_.name, "~policy '", policy, "' was trained for robot '", info.robot,
                      "', not the robot file's '", robot_.name, "' (", robot_config, ")");
    COPYCAT_CHECK_ARG(info.obs_dim == obs && info.act_dim == act, "~policy '", policy, "' sees ",
                      info.obs_dim, " values and sends ", info.act_dim, " commands; the robot file '",
                      robot_config, "' observes ", obs, " and commands ", act);
    COPYCAT_CHECK_ARG(robot_.observe_velocities.empty(),
                      "~io standard: observe_velocities is not served yet (joint positions only, the paper's "
                      "setting)");
    const double period = copycat::sim::ControlPeriod(robot_, *model);
    if (rate_hz <= 0) rate_hz = 1.0 / period;
    period_s_ = 1.0 / rate_hz;
    copycat::control::GuardOptions g = copycat::control::GuardOptionsFor(robot_);
    g.stale_after_s = stale_after_s;
    g.max_delta = max_delta;
    g.on_stale = on_stale;
    guard_ = std::make_unique<copycat::control::CommandGuard>(g);
    // A window of history periods, with a period's slack.
    buffer_ =
        std::make_unique<copycat::control::JointStateBuffer>(robot_.observe, (info.history + 1) * period_s_);
    window_.resize(static_cast<size_t>(info.input_dim()));
    trajectory_ = command_type == "trajectory";
    if (trajectory_) {
      trajectory_pub_ = nh.advertise<trajectory_msgs::JointTrajectory>(topics::kJointTrajectory, 1);
    } else {
      command_pub_ = nh.advertise<std_msgs::Float64MultiArray>(topics::kCommand, 1);
    }
    diagnostics_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 1);
    state_sub_ = nh.subscribe(topics::kJointStates, 100, &StandardPolicyNode::OnState, this,
                              ros::TransportHints().tcpNoDelay());
    estop_sub_ = nh.subscribe("estop", 1, &StandardPolicyNode::OnEstop, this);
    tick_ = nh.createWallTimer(ros::WallDuration(period_s_), &StandardPolicyNode::OnTick, this);
    diagnostics_timer_ = nh.createWallTimer(ros::WallDuration(1.0), &StandardPolicyNode::OnDiagnostics, this);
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
    if (buffer_->complete()) guard_->StateReceived(buffer_->latest_stamp());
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
    } else if (buffer_->Window(now, period_s_, policy_->info().history, window_.data())) {
      copycat::nn::Mat w(static_cast<Eigen::Index>(window_.size()), 1);
      for (size_t i = 0; i < window_.size(); ++i)
        w(static_cast<Eigen::Index>(i), 0) = static_cast<float>(window_[i]);
      const copycat::nn::Mat& a = policy_->Act(w);
      command.resize(static_cast<size_t>(a.rows()));
      for (Eigen::Index i = 0; i < a.rows(); ++i) command[static_cast<size_t>(i)] = a(i, 0);
      proposal = command.data();
    }
    const uint64_t trips = guard_->health().watchdog_trips;
    const copycat::control::GuardDecision d = guard_->Tick(now, proposal);
    if (guard_->health().watchdog_trips > trips)
      ROS_WARN("policy_node: %s", guard_->health().last_event.c_str());
    if (!d.send) return;
    if (trajectory_) {
      trajectory_pub_.publish(CommandTrajectoryMsg(layout_, d.command, 2 * period_s_, ros::Time(0)));
    } else {
      command_pub_.publish(CommandArrayMsg(d.command));
    }
  }

  void OnDiagnostics(const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    const copycat::control::GuardHealth& h = guard_->health();
    diagnostic_msgs::DiagnosticStatus s;
    s.name = "policy_node: " + ros::this_node::getName();
    s.hardware_id = robot_.name;
    s.level =
        h.estop || h.stale ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK;
    s.message = h.estop ? "e-stop engaged" : h.stale ? "stale joint_states: not commanding" : "commanding";
    const auto kv = [&](const std::string& k, const std::string& v) {
      diagnostic_msgs::KeyValue x;
      x.key = k;
      x.value = v;
      s.values.push_back(x);
    };
    kv("rate_hz", StrCat(1.0 / period_s_));
    kv("ticks", StrCat(h.ticks));
    kv("commands_sent", StrCat(h.sent));
    kv("state_age_s", StrCat(h.state_age_s));
    kv("clamped", StrCat(h.clamped));
    kv("rate_limited", StrCat(h.rate_limited));
    kv("refused_nonfinite_commands", StrCat(h.refused_nonfinite));
    kv("refused_joint_states", StrCat(refused_states_));
    kv("watchdog_trips", StrCat(h.watchdog_trips));
    kv("last_event", h.last_event);
    kv("last_refused_joint_state", last_refusal_);
    diagnostic_msgs::DiagnosticArray a;
    a.header.stamp = ros::Time::now();
    a.status.push_back(s);
    diagnostics_pub_.publish(a);
  }

  ros::NodeHandle pnh_;
  copycat::sim::RobotFile robot_;
  TrajectoryLayout layout_;
  std::unique_ptr<copycat::il::Policy> policy_;
  std::unique_ptr<copycat::control::CommandGuard> guard_;
  std::unique_ptr<copycat::control::JointStateBuffer> buffer_;
  std::vector<double> window_;
  double period_s_ = 0.01;
  bool trajectory_ = false;
  uint64_t refused_states_ = 0;
  std::string last_refusal_;
  std::mutex mutex_;
  ros::Publisher command_pub_, trajectory_pub_, diagnostics_pub_;
  ros::Subscriber state_sub_, estop_sub_;
  ros::WallTimer tick_, diagnostics_timer_;
};

}  // namespace

std::unique_ptr<PolicyNode> MakeStandardPolicyNode(const ros::NodeHandle& nh, const ros::NodeHandle& pnh) {
  return std::make_unique<StandardPolicyNode>(nh, pnh);
}

}  // namespace copycat_ros
