// policy_node: serves an imitation policy. Keeps the observation history window (edge
// padded at each episode start, as in evaluation) and answers every `observation` with an
// `action` for the same episode and step, `source` = the checksum of the policy that acted.
//
// ~load_policy swaps a checkpoint in the way ros_control switches controllers: validate
// first (in the service thread: file, format, robot, observation mode, sizes, history),
// switch at the next observation tick (the window carries over: bumpless), give up after
// the timeout; on any failure the old policy keeps control and the status says why.
#include <ros/callback_queue.h>

#include <condition_variable>
#include <mutex>

#include "copycat/common/check.h"
#include "copycat/il/policy.h"
#include "copycat_imitation/Action.h"
#include "copycat_imitation/LoadPolicy.h"
#include "copycat_imitation/Observation.h"
#include "copycat_ros/conversions.h"
#include "copycat_ros/inline_queue.h"
#include "copycat_ros/node_params.h"
#include "copycat_ros/policy_loading.h"
#include "copycat_ros/nodes.h"
#include "copycat_ros/topics.h"

namespace copycat_ros {
namespace {

using copycat::StrCat;
using Srv = copycat_imitation::LoadPolicy;

using Loaded = LoadedPolicy;

class PolicyNodeImpl : public PolicyNode {
 public:
  PolicyNodeImpl(ros::NodeHandle nh, const ros::NodeHandle& pnh) : pnh_(pnh) {
    NodeParams p(pnh_);
    p.Get<std::string>("io", "copycat");  // read by PolicyNode::Create
    const std::string initial = p.Get<std::string>("policy", "");
    robot_ = p.Get<std::string>("robot", "");
    p.CheckNoUnknown();
    pub_ = nh.advertise<copycat_imitation::Action>(topics::kAction, 100);
    // Observations are answered in the thread that delivers them: roscpp's network thread
    // as they are read, or, in one process, inside the simulator's publish (inline_queue.h).
    ros::NodeHandle obs_nh = nh;
    obs_nh.setCallbackQueue(&inline_queue_);
    sub_ = obs_nh.subscribe(topics::kObservation, 100, &PolicyNodeImpl::OnObservation, this,
                            ros::TransportHints().tcpNoDelay());
    if (!initial.empty()) {
      Srv::Response res;
      Loaded l;
      Validate(initial, nullptr, &res, &l);
      COPYCAT_CHECK_ARG(res.status == Srv::Response::OK, "~policy: ", res.message);
      Install(std::move(l));
    }
    // The service has its own queue and thread: it waits for a tick of the main queue.
    ros::NodeHandle srv_nh = pnh_;
    srv_nh.setCallbackQueue(&service_queue_);
    srv_ = srv_nh.advertiseService("load_policy", &PolicyNodeImpl::OnLoad, this);
    service_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &service_queue_);
    service_spinner_->start();
  }

 private:
  // Fills res with NOT_FOUND / CORRUPT / INCOMPATIBLE, or OK with *out set. `in_control` is
  // the info of the policy in control (null: none). Runs without the lock: loading a
  // checkpoint must not delay a tick.
  void Validate(const std::string& path, const copycat::il::PolicyInfo* in_control, Srv::Response* res,
                Loaded* out) {
    Loaded l;
    LoadPolicyCheckpoint(path, res, &l);
    if (res->status != Srv::Response::OK) return;
    const copycat::il::PolicyInfo& n = l.policy->info();
    std::string why;
    if (!robot_.empty() && n.robot != robot_) why = StrCat("robot '", n.robot, "', expected '", robot_, "'");
    if (in_control != nullptr) {
      const copycat::il::PolicyInfo& c = *in_control;
      if (n.robot != c.robot) why = StrCat("robot '", n.robot, "' (in control: '", c.robot, "')");
      if (n.obs_mode != c.obs_mode) why = "a different observation mode than the policy in control";
      if (n.obs_dim != c.obs_dim || n.act_dim != c.act_dim) {
        why = StrCat(n.obs_dim, " observation / ", n.act_dim, " action values (in control: ", c.obs_dim,
                     " / ", c.act_dim, ")");
      }
      if (n.history != c.history) why = StrCat("history ", n.history, " (in control: ", c.history, ")");
    }
    if (!why.empty()) {
      res->status = Srv::Response::INCOMPATIBLE;
      res->message = StrCat("'", path, "' rejected: ", why);
      return;
    }
    *out = std::move(l);
  }

  // Runs the candidate on the window of the current episode (a window of zeros before the
  // first observation) and refuses it (CORRUPT) unless every action value is finite: a policy
  // that would output NaN never takes control, and the old one keeps it.
  void Probe(const std::string& path, Loaded* candidate, Srv::Response* res) {
    const int dim = candidate->policy->info().input_dim();
    copycat::nn::Mat window = copycat::nn::Mat::Zero(dim, 1);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (runner_ && runner_->started() && runner_->window().rows() == dim) window = runner_->window();
    }
    ProbePolicy(path, *candidate->policy, window, res);
  }

  void Install(Loaded l) {
    // The runner switches while the old policy still lives (it compares the two windows).
    if (runner_) {
      runner_->Switch(*l.policy);
    } else {
      runner_ = std::make_unique<copycat::il::PolicyRunner>(*l.policy);
    }
    obs_dim_ = l.policy->info().obs_dim;
    current_ = std::move(l);
    ROS_INFO("policy_node: %s policy %s in control", current_.policy->info().method.c_str(),
             current_.checksum.c_str());
  }

  bool OnLoad(Srv::Request& req, Srv::Response& res) {
    std::lock_guard<std::mutex> one_at_a_time(load_mutex_);
    std::unique_ptr<copycat::il::PolicyInfo> in_control;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (current_.policy) in_control = std::make_unique<copycat::il::PolicyInfo>(current_.policy->info());
    }
    Loaded candidate;
    Validate(req.path, in_control.get(), &res, &candidate);
    if (res.status == Srv::Response::OK) Probe(req.path, &candidate, &res);
    std::unique_lock<std::mutex> lock(mutex_);
    if (res.status == Srv::Response::OK) {
      if (!current_.policy) {
        Install(std::move(candidate));  // nothing in control: nothing to be bumpless with
      } else {
        pending_ = std::make_unique<Loaded>(std::move(candidate));
        const double timeout = req.timeout_s > 0 ? req.timeout_s : 1.0;
        const bool swapped =
            cv_.wait_for(lock, std::chrono::duration<double>(timeout), [&] { return pending_ == nullptr; });
        if (!swapped) {
          pending_.reset();
          res.status = Srv::Response::TIMEOUT;
          res.message =
              StrCat("no observation tick within ", timeout, " s; '", req.path, "' was not switched in");
        }
      }
    }
    if (res.status == Srv::Response::OK) res.message = StrCat("'", req.path, "' in control");
    if (res.status != Srv::Response::OK) ROS_WARN("policy_node: load_policy: %s", res.message.c_str());
    res.checksum = current_.checksum;
    return true;
  }

  void OnObservation(const copycat_imitation::Observation::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (pending_) {  // the tick boundary: switch before acting
      Install(std::move(*pending_));
      pending_.reset();
      cv_.notify_all();
    }
    if (!current_.policy) {
      COPYCAT_WALL_THROTTLE(WARN, 5.0, "policy_node: no policy loaded (call ~load_policy); observations ignored");
      return;
    }
    if (static_cast<int>(msg->positions.size()) != obs_dim_) {
      COPYCAT_WALL_THROTTLE(ERROR, 1.0, "policy_node: observation has %zu values; the policy expects %d",
                         msg->positions.size(), obs_dim_);
      return;
    }
    const bool start = msg->step == 0 || msg->episode != episode_;
    if (start || msg->step != step_ || !runner_->started()) runner_->Observe(msg->positions.data(), start);
    episode_ = msg->episode;
    step_ = msg->step;
    const copycat::nn::Mat& a = runner_->Act();
    action_.assign(a.data(), a.data() + a.rows());
    // A shared pointer: delivered inside this call to a simulator in this process (see sim_node.cpp).
    auto out = boost::make_shared<copycat_imitation::Action>(
        ActionMsg(msg->episode, msg->step, action_, msg->header.stamp));
    out->source = current_.checksum;
    pub_.publish(out);
  }

  ros::NodeHandle pnh_;
  std::string robot_;
  InlineCallbackQueue inline_queue_;
  ros::Publisher pub_;
  ros::Subscriber sub_;
  ros::CallbackQueue service_queue_;
  ros::ServiceServer srv_;
  std::unique_ptr<ros::AsyncSpinner> service_spinner_;

  std::mutex mutex_, load_mutex_;
  std::condition_variable cv_;
  Loaded current_;
  std::unique_ptr<Loaded> pending_;
  std::unique_ptr<copycat::il::PolicyRunner> runner_;  // the window, written once (il/policy.h)
  int obs_dim_ = 0;
  uint32_t episode_ = 0, step_ = 0;
  std::vector<double> action_;
};

}  // namespace

// src/ros/standard_policy_node.cpp
std::unique_ptr<PolicyNode> MakeStandardPolicyNode(const ros::NodeHandle& nh, const ros::NodeHandle& pnh);

std::unique_ptr<PolicyNode> PolicyNode::Create(const ros::NodeHandle& nh, const ros::NodeHandle& pnh) {
  // ~io: copycat (the package's own topics, the default) or standard (a ros_control loop).
  std::string io = "copycat";
  pnh.param<std::string>("io", io, "copycat");
  COPYCAT_CHECK_ARG(io == "copycat" || io == "standard", "~io is '", io,
                    "'; expected copycat (observation/action topics) or standard (joint_states in, command out)");
  if (io == "standard") return MakeStandardPolicyNode(nh, pnh);
  return std::make_unique<PolicyNodeImpl>(nh, pnh);
}

}  // namespace copycat_ros
