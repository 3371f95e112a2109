// dagger_node: DAgger through the live graph (core il/dagger.h for the labelling, the
// aggregation and the retraining). The learner runs in policy_node and drives sim_node; a
// round resets the sim, records the visited states from the topics, labels exactly its
// queries with the expert, aggregates them with everything before, retrains the policy in
// control (warm start) and hot-swaps the result into policy_node through its
// ~load_policy (the node suite's status codes). A failed round leaves the previous policy in
// control; the aggregated data is saved (atomically) as soon as it is labelled.
#include <ros/callback_queue.h>

#include <condition_variable>
#include <cstdio>
#include <map>
#include <mutex>

#include "copycat/common/check.h"
#include "copycat/common/options.h"
#include "copycat/common/paths.h"
#include "copycat/common/rng.h"
#include "copycat/il/dagger.h"
#include "copycat/rl/trpo.h"
#include "copycat_imitation/Action.h"
#include "copycat_imitation/DaggerProgress.h"
#include "copycat_imitation/FullState.h"
#include "copycat_imitation/LoadPolicy.h"
#include "copycat_imitation/Observation.h"
#include "copycat_imitation/QueryExpert.h"
#include "copycat_imitation/Reset.h"
#include "copycat_imitation/RunRound.h"
#include "copycat_imitation/StepInfo.h"
#include "copycat_ros/demo_bag.h"
#include "copycat_ros/node_params.h"
#include "copycat_ros/topics.h"

namespace copycat_ros {
namespace {

using copycat::StrCat;
namespace il = copycat::il;

// The messages of one step as they arrive.
struct Seen {
  std::vector<double> positions, full, action;
};

class DaggerNode {
 public:
  DaggerNode() : pnh_("~") {
    NodeParams p(pnh_);
    robot_ = p.Get<std::string>("robot", "hopper");
    std::string expert = p.Get<std::string>("expert", "");
    demos_path_ = p.Get<std::string>("demos", "demos.bag");
    current_ = p.Get<std::string>("policy", "");
    dir_ = p.Get<std::string>("dir", "dagger");
    const std::string config = p.Get<std::string>("config", "");
    const int budget = p.Get("queries", -1);
    const int round_iterations = p.Get("round_iterations", 0);
    const int seed = p.Get("seed", -1);
    auto_rounds_ = p.Get("auto_rounds", false);
    load_service_ = p.Get<std::string>("load_policy_service", "policy/load_policy");
    reset_service_ = p.Get<std::string>("sim_reset_service", "sim/reset");
    p.CheckNoUnknown();
    options_ = copycat::LoadOptionsFile<il::DaggerOptions>(
        config.empty() ? copycat::FindDataFile("config/online/dagger.yaml") : config, "dagger");
    if (budget >= 0) options_.queries = budget;
    if (round_iterations > 0) options_.round_iterations = round_iterations;
    if (seed >= 0) options_.seed = static_cast<uint64_t>(seed);
    options_.Validate();
    if (expert.empty()) expert = copycat::rl::ShippedExpertPath(robot_);
    expert_ = copycat::rl::Expert::Load(expert);
    COPYCAT_CHECK_ARG(expert_->robot() == robot_, "~expert '", expert, "' is for '", expert_->robot(), "'");
    copycat::MakeDirs(dir_);

    ros::NodeHandle nh;
    const auto hints = ros::TransportHints().tcpNoDelay();
    subs_.push_back(nh.subscribe<copycat_imitation::Observation>(
        topics::kObservation, 10000,
        [this](const auto& m) { Put(m->episode, m->step, &Seen::positions, m->positions); },
        ros::VoidConstPtr(), hints));
    subs_.push_back(nh.subscribe<copycat_imitation::FullState>(
        topics::kFullState, 10000,
        [this](const auto& m) { Put(m->episode, m->step, &Seen::full, m->observation); }, ros::VoidConstPtr(),
        hints));
    subs_.push_back(nh.subscribe<copycat_imitation::Action>(
        topics::kAction, 10000, [this](const auto& m) { Put(m->episode, m->step, &Seen::action, m->action); },
        ros::VoidConstPtr(), hints));
    subs_.push_back(nh.subscribe<copycat_imitation::StepInfo>(
        topics::kStepInfo, 10000,
        [this](const copycat_imitation::StepInfo::ConstPtr& m) {
          std::lock_guard<std::mutex> l(mutex_);
          if (recording_ && m->episode >= first_episode_ && (m->terminated || m->truncated)) {
            length_[m->episode] = static_cast<int>(m->step);
            cv_.notify_all();
          }
        },
        ros::VoidConstPtr(), hints));
    progress_ = pnh_.advertise<copycat_imitation::DaggerProgress>("progress", 10, true);
    query_srv_ = pnh_.advertiseService("query_expert", &DaggerNode::OnQuery, this);
    round_srv_ = pnh_.advertiseService("run_round", &DaggerNode::OnRound, this);
  }

  bool auto_rounds() const { return auto_rounds_; }

  // All the remaining rounds (dagger.launch); false if one failed.
  bool RunAll() {
    while (round_ < options_.rounds && ros::ok()) {
      copycat_imitation::RunRound srv;
      OnRound(srv.request, srv.response);
      if (!srv.response.ok) {
        ROS_ERROR("dagger_node: %s", srv.response.message.c_str());
        return false;
      }
    }
    return true;
  }

 private:
  void Put(uint32_t episode, uint32_t step, std::vector<double> Seen::*field, const std::vector<double>& v) {
    std::lock_guard<std::mutex> l(mutex_);
    if (!recording_ || episode < first_episode_) return;
    auto& slot = seen_[{episode, step}].*field;
    if (slot.empty()) slot = v;
    cv_.notify_all();
  }

  // Finished episodes' steps, in order, when every message of them is in.
  int64_t CompleteSteps(std::vector<il::VisitedStep>* out) {
    int64_t n = 0;
    int index = 0;
    for (const auto& [episode, len] : length_) {
      bool whole = true;
      for (int t = 0; t < len && whole; ++t) {
        auto it = seen_.find({episode, static_cast<uint32_t>(t)});
        whole = it != seen_.end() && !it->second.positions.empty() && !it->second.full.empty() &&
                !it->second.action.empty();
      }
      if (!whole) continue;
      n += len;
      if (out == nullptr) continue;
      for (int t = 0; t < len; ++t) {
        const Seen& s = seen_.at({episode, static_cast<uint32_t>(t)});
        il::VisitedStep v;
        v.episode = index;
        v.t = t;
        v.positions = Eigen::Map<const Eigen::VectorXd>(s.positions.data(), s.positions.size());
        v.full = Eigen::Map<const Eigen::VectorXd>(s.full.data(), s.full.size());
        v.executed = Eigen::Map<const Eigen::VectorXd>(s.action.data(), s.action.size());
        out->push_back(std::move(v));
      }
      ++index;
    }
    return n;
  }

  void Publish(const std::string& status) {
    copycat_imitation::DaggerProgress m;
    m.header.stamp = ros::Time::now();
    m.round = round_;
    m.queries_used = used_;
    m.budget = options_.queries;
    m.dataset_windows = aggregated_ ? il::CountWindows(*aggregated_, history_) : 0;
    m.checkpoint = current_;
    m.status = status;
    progress_.publish(m);
  }

  bool OnQuery(copycat_imitation::QueryExpert::Request& req, copycat_imitation::QueryExpert::Response& res) {
    std::lock_guard<std::mutex> one(round_mutex_);
    const int nf = expert_->policy().obs_dim(), nu = expert_->policy().act_dim();
    res.queries_left = options_.queries - used_;
    if (req.states.size() != static_cast<size_t>(req.count) * nf) {
      res.status = res.BAD_REQUEST;
      res.message =
          StrCat(req.states.size(), " values for ", req.count, " states of ", nf, " (", robot_, ")");
      return true;
    }
    if (used_ + req.count > options_.queries) {
      res.status = res.BUDGET_EXHAUSTED;
      res.message = StrCat(req.count, " queries asked, ", res.queries_left, " left of ", options_.queries);
      return true;
    }
    res.actions.resize(static_cast<size_t>(req.count) * nu);
    for (uint32_t i = 0; i < req.count; ++i) expert_->Act(&req.states[i * nf], &res.actions[i * nu]);
    used_ += req.count;
    res.queries_left = options_.queries - used_;
    res.status = res.OK;
    Publish("query_expert");
    return true;
  }

  bool OnRound(copycat_imitation::RunRound::Request& req, copycat_imitation::RunRound::Response& res) {
    std::lock_guard<std::mutex> one(round_mutex_);
    try {
      RunRound(req, &res);
    } catch (const std::exception& e) {
      res.ok = false;
      res.message = StrCat("round ", round_ + 1, " failed: ", e.what(), " (", current_, " stays in control)");
    }
    res.round = round_;
    res.total_queries = used_;
    if (aggregated_) res.dataset_windows = il::CountWindows(*aggregated_, history_);
    Publish(res.ok ? "round done" : res.message);
    if (!res.ok) ROS_ERROR("dagger_node: %s", res.message.c_str());
    return true;
  }

  void RunRound(const copycat_imitation::RunRound::Request& req, copycat_imitation::RunRound::Response* res) {
    COPYCAT_CHECK_ARG(!current_.empty() && copycat::FileExists(current_),
                      "no policy in control to start from (set ~policy)");
    if (!aggregated_) {  // first round: the offline demonstrations and the policy trained on them
      aggregated_ = std::make_unique<copycat::data::DemoSet>(ReadDemoBag(demos_path_));
      COPYCAT_CHECK_ARG(aggregated_->env.robot == robot_, "~demos '", demos_path_, "' are for '",
                        aggregated_->env.robot, "'");
      history_ = il::Policy::Load(current_)->info().history;
    }
    const int64_t q =
        req.queries > 0 ? req.queries : il::QueriesOfRound(options_, std::min(round_ + 1, options_.rounds));
    COPYCAT_CHECK_ARG(used_ + q <= options_.queries, q, " queries asked, ", options_.queries - used_,
                      " left of ", options_.queries);
    const double timeout = req.timeout_s > 0 ? req.timeout_s : 120.0;

    // Roll the learner out from a fresh episode until enough whole episodes are in.
    copycat_imitation::Reset reset;
    reset.request.use_seed = true;
    reset.request.seed = copycat::MixSeed(options_.seed, 5000 + static_cast<uint64_t>(round_));
    {
      std::lock_guard<std::mutex> l(mutex_);
      seen_.clear();
      length_.clear();
      first_episode_ = 0;  // everything until the reset says which episode is new
      recording_ = true;
    }
    COPYCAT_CHECK_ARG(ros::service::call(reset_service_, reset) && reset.response.ok,
                      "cannot reset the sim through '", reset_service_, "'");
    std::vector<il::VisitedStep> steps;
    {
      std::unique_lock<std::mutex> l(mutex_);
      first_episode_ = reset.response.episode;
      for (auto it = seen_.begin(); it != seen_.end();)
        it = it->first.first < first_episode_ ? seen_.erase(it) : ++it;
      for (auto it = length_.begin(); it != length_.end();)
        it = it->first < first_episode_ ? length_.erase(it) : ++it;
      const bool enough = cv_.wait_for(l, std::chrono::duration<double>(timeout),
                                       [&] { return CompleteSteps(nullptr) >= q && !length_.empty(); });
      recording_ = false;
      COPYCAT_CHECK_ARG(enough, "the rollout gave ", CompleteSteps(nullptr), " whole-episode states in ",
                        timeout, " s; ", q, " needed");
      CompleteSteps(&steps);
    }

    // Label, aggregate, save (atomically), retrain from the policy in control, swap.
    copycat::sim::EnvOptions env = aggregated_->env;
    const copycat::data::DemoSet labelled =
        il::LabelVisited(&steps, q, *expert_, history_, env, copycat::MixSeed(options_.seed, 6000 + round_));
    il::Aggregate(aggregated_.get(), labelled);
    used_ += q;
    const int round = round_ + 1;
    const std::string bag = dir_ + "/aggregated.bag";
    WriteDemoBag(bag + ".tmp", *aggregated_);
    COPYCAT_CHECK_ARG(std::rename((bag + ".tmp").c_str(), bag.c_str()) == 0, "cannot move ", bag,
                      " into place");

    auto policy = il::Policy::Load(current_);
    const std::string ckpt = StrCat(dir_, "/round", round, ".ckpt");
    il::RetrainRound(options_, *aggregated_, round, policy.get(), ckpt);
    copycat_imitation::LoadPolicy swap;
    swap.request.path = ckpt;
    swap.request.timeout_s = 5.0;
    COPYCAT_CHECK_ARG(ros::service::call(load_service_, swap), "cannot call '", load_service_, "'");
    COPYCAT_CHECK_ARG(swap.response.status == swap.response.OK, "policy_node refused ", ckpt, ": ",
                      swap.response.message);
    current_ = ckpt;
    round_ = round;
    res->ok = true;
    res->queries = q;
    res->checkpoint = ckpt;
    res->message = StrCat("round ", round, ": ", q, " queries, ", used_, " of ", options_.queries, " used, ",
                          ckpt, " in control (", swap.response.checksum, ")");
    ROS_INFO("dagger_node: %s", res->message.c_str());
  }

  ros::NodeHandle pnh_;
  std::string robot_, demos_path_, current_, dir_, load_service_, reset_service_;
  il::DaggerOptions options_;
  bool auto_rounds_ = false;
  std::unique_ptr<copycat::rl::Expert> expert_;
  std::unique_ptr<copycat::data::DemoSet> aggregated_;
  int history_ = 2, round_ = 0;
  int64_t used_ = 0;

  std::mutex round_mutex_;  // one round or query batch at a time
  std::mutex mutex_;        // the recording
  std::condition_variable cv_;
  bool recording_ = false;
  uint32_t first_episode_ = 0;
  std::map<std::pair<uint32_t, uint32_t>, Seen> seen_;
  std::map<uint32_t, int> length_;

  std::vector<ros::Subscriber> subs_;
  ros::Publisher progress_;
  ros::ServiceServer query_srv_, round_srv_;
};

int Main() {
  DaggerNode node;
  ros::AsyncSpinner spinner(4);
  spinner.start();
  if (node.auto_rounds()) return node.RunAll() ? 0 : 1;
  ros::waitForShutdown();
  return 0;
}

}  // namespace
}  // namespace copycat_ros

int main(int argc, char** argv) {
  return copycat_ros::RunNode("dagger_node", argc, argv, &copycat_ros::Main);
}
