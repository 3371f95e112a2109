// demo_recorder: records the graph's observation, full_state, action and step_info into a
// demonstration bag (copycat_ros/demo_bag.h: the same bag `copycat record` writes). Whole
// episodes only: an episode goes into the bag once its last step_info and every message of
// its steps have arrived. Stops after ~episodes episodes or ~transitions transitions (whole
// episodes, as `copycat record`); on SIGINT/SIGTERM it closes the bag with every finished
// episode and exits.
#include <ros/callback_queue.h>
#include <std_srvs/SetBool.h>

#include <csignal>
#include <map>
#include <set>

#include "copycat/common/check.h"
#include "copycat/common/options.h"
#include "copycat/common/paths.h"
#include "copycat/rl/trpo.h"
#include "copycat_imitation/Action.h"
#include "copycat_imitation/FullState.h"
#include "copycat_imitation/Observation.h"
#include "copycat_imitation/StepInfo.h"
#include "copycat_ros/demo_bag.h"
#include "copycat_ros/node_params.h"
#include "copycat_ros/topics.h"

namespace copycat_ros {
namespace {

namespace data = copycat::data;
std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

// The messages of one episode as they arrive, by step.
struct Partial {
  std::map<uint32_t, std::vector<double>> obs, full, act;
  std::map<uint32_t, copycat_imitation::StepInfo> info;  // by the step that produced it
  int length = -1;                                       // known once the done step_info came
};

class Recorder {
 public:
  Recorder() : pnh_("~") {
    NodeParams p(pnh_);
    out_ = p.Get<std::string>("out", "demos.bag");
    max_episodes_ = p.Get("episodes", 0);
    max_transitions_ = p.Get("transitions", 0);
    set_.env.robot = p.Get<std::string>("robot", "hopper");
    set_.env.protocol =
        copycat::EnumFromString<copycat::sim::Protocol>(p.Get<std::string>("protocol", "paper"), "~protocol");
    set_.env.clip_actions = p.Get("clip_actions", true);
    set_.seed = static_cast<uint64_t>(p.Get("seed", 0));
    std::string expert = p.Get<std::string>("expert", "");
    unpause_ = p.Get<std::string>("unpause_service", "");
    p.CheckNoUnknown();
    if (expert.empty()) expert = copycat::rl::ShippedExpertPath(set_.env.robot);
    set_.expert_path = expert;
    set_.expert_checksum = copycat::rl::Expert::Load(expert)->checksum();
    const copycat::sim::Env probe(set_.env);
    np_ = probe.obs_dim(copycat::sim::ObsMode::kPositions);
    nf_ = probe.obs_dim(copycat::sim::ObsMode::kFull);
    nu_ = probe.action_dim();
    copycat::MakeParentDirs(out_);
    // The metadata goes in first: a killed recorder's bag, reindexed, still reads back.
    writer_ = std::make_unique<DemoBagWriter>(out_, probe.timing().dt_s, data::Metadata(set_));

    ros::NodeHandle nh;
    const auto hints = ros::TransportHints().tcpNoDelay();
    subs_.push_back(nh.subscribe<copycat_imitation::Observation>(
        topics::kObservation, 10000,
        [this](const auto& m) {
          Put(m->episode, m->step, m->positions, np_, &Of(m->episode).obs, "observation");
        },
        ros::VoidConstPtr(), hints));
    subs_.push_back(nh.subscribe<copycat_imitation::FullState>(
        topics::kFullState, 10000,
        [this](const auto& m) {
          Put(m->episode, m->step, m->observation, nf_, &Of(m->episode).full, "full_state");
        },
        ros::VoidConstPtr(), hints));
    subs_.push_back(nh.subscribe<copycat_imitation::Action>(
        topics::kAction, 10000,
        [this](const auto& m) { Put(m->episode, m->step, m->action, nu_, &Of(m->episode).act, "action"); },
        ros::VoidConstPtr(), hints));
    subs_.push_back(nh.subscribe<copycat_imitation::StepInfo>(
        topics::kStepInfo, 10000,
        [this](const copycat_imitation::StepInfo::ConstPtr& m) {
          if (m->step == 0) return;
          Partial& p = Of(m->episode);
          p.info[m->step - 1] = *m;
          if (m->terminated || m->truncated) p.length = static_cast<int>(m->step);
          TryFinish(m->episode);
        },
        ros::VoidConstPtr(), hints));
    ROS_INFO("demo_recorder: recording %s into %s (episodes %d, transitions %d; 0 = until stopped)",
             set_.env.robot.c_str(), out_.c_str(), max_episodes_, max_transitions_);
  }

  // With ~unpause_service (a sim started paused): once every topic has its publisher,
  // unpause the sim, so that the recording starts at its first observation.
  void UnpauseWhenConnected() {
    if (unpause_.empty() || unpaused_) return;
    for (const auto& s : subs_) {
      if (s.getNumPublishers() == 0) return;
    }
    std_srvs::SetBool srv;
    srv.request.data = false;
    unpaused_ = ros::service::call(unpause_, srv) && srv.response.success;
    if (unpaused_) ROS_INFO("demo_recorder: connected; %s called to start the run", unpause_.c_str());
  }

  bool done() const {
    return (max_episodes_ > 0 && static_cast<int>(set_.episodes.size()) >= max_episodes_) ||
           (max_transitions_ > 0 && set_.transitions() >= max_transitions_);
  }

  void Close() {
    writer_->Close(data::Metadata(set_));
    ROS_INFO("demo_recorder: %zu episodes, %lld transitions -> %s (%zu unfinished dropped)",
             set_.episodes.size(), static_cast<long long>(set_.transitions()), out_.c_str(), partial_.size());
  }

 private:
  Partial& Of(uint32_t episode) { return partial_[episode]; }

  void Put(uint32_t episode, uint32_t step, const std::vector<double>& v, int size,
           std::map<uint32_t, std::vector<double>>* into, const char* what) {
    if (done() || finished_.count(episode)) return;
    if (static_cast<int>(v.size()) != size) {
      COPYCAT_WALL_THROTTLE(ERROR, 1.0,
                         "demo_recorder: %s of episode %u step %u has %zu values; expected %d (not recorded)",
                         what, episode, step, v.size(), size);
      return;
    }
    into->emplace(step, v);  // a repeated message for a step keeps the first
    TryFinish(episode);
  }

  void TryFinish(uint32_t episode) {
    Partial& p = partial_[episode];
    const size_t n = static_cast<size_t>(p.length);
    if (p.length < 1 || p.obs.size() < n || p.full.size() < n || p.act.size() < n || p.info.size() < n)
      return;
    if (p.obs.begin()->first != 0) {  // started recording mid-episode: not a demonstration
      partial_.erase(episode);
      return;
    }
    data::Episode ep;
    ep.positions.resize(np_, p.length);
    ep.full.resize(nf_, p.length);
    ep.actions.resize(nu_, p.length);
    ep.rewards.resize(p.length);
    for (int t = 0; t < p.length; ++t) {
      const uint32_t k = static_cast<uint32_t>(t);
      if (!p.obs.count(k) || !p.full.count(k) || !p.act.count(k) || !p.info.count(k)) return;  // gap: wait
      ep.positions.col(t) = Eigen::Map<const Eigen::VectorXd>(p.obs[k].data(), np_);
      ep.full.col(t) = Eigen::Map<const Eigen::VectorXd>(p.full[k].data(), nf_);
      ep.actions.col(t) = Eigen::Map<const Eigen::VectorXd>(p.act[k].data(), nu_);
      ep.rewards[t] = p.info[k].reward;
    }
    ep.terminated = p.info[static_cast<uint32_t>(p.length - 1)].terminated;
    writer_->WriteEpisode(episode, ep);
    set_.episodes.push_back(std::move(ep));
    finished_.insert(episode);
    partial_.erase(episode);
  }

  ros::NodeHandle pnh_;
  std::string out_;
  int max_episodes_ = 0, max_transitions_ = 0, np_ = 0, nf_ = 0, nu_ = 0;
  data::DemoSet set_;
  std::unique_ptr<DemoBagWriter> writer_;
  std::map<uint32_t, Partial> partial_;
  std::set<uint32_t> finished_;
  std::vector<ros::Subscriber> subs_;
  std::string unpause_;
  bool unpaused_ = false;
};

int Main() {
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  Recorder rec;
  while (ros::ok() && !g_stop && !rec.done()) {
    rec.UnpauseWhenConnected();
    ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.01));
  }
  rec.Close();
  ros::shutdown();
  return 0;
}

}  // namespace
}  // namespace copycat_ros

int main(int argc, char** argv) {
  std::signal(SIGXFSZ, SIG_IGN);  // a file-size limit becomes a write error the writer reports
  return copycat_ros::RunNode("demo_recorder", argc, argv, &copycat_ros::Main,
                              ros::init_options::NoSigintHandler);
}
