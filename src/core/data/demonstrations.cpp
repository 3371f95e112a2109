#include "copycat/data/demonstrations.h"

#include <cmath>

#include "copycat/common/check.h"
#include "copycat/common/hash.h"
#include "copycat/common/options.h"
#include "copycat/common/table.h"
#include "copycat/common/yaml_text.h"

#ifndef COPYCAT_VERSION
#define COPYCAT_VERSION "unknown"
#endif

namespace copycat::data {

int64_t DemoSet::transitions() const {
  int64_t n = 0;
  for (const auto& e : episodes) n += e.length();
  return n;
}

std::string DemoSet::ContentHash() const {
  uint64_t h = kFnv1aOffset;
  for (const auto& e : episodes) {
    for (const Eigen::MatrixXd* m : {&e.positions, &e.actions}) {
      const int64_t shape[2] = {m->rows(), m->cols()};
      h = Fnv1a(shape, sizeof(shape), h);
      h = Fnv1a(m->data(), sizeof(double) * static_cast<size_t>(m->size()), h);
    }
  }
  return Format("%016llx", static_cast<unsigned long long>(h));
}

double DemoSet::mean_return() const {
  if (episodes.empty()) return 0.0;
  double s = 0;
  for (const auto& e : episodes) s += e.rewards.sum();
  return s / episodes.size();
}

std::string SoftwareVersion() { return COPYCAT_VERSION; }

std::string Metadata(const DemoSet& set) {
  YAML::Node meta;
  meta["robot"] = set.env.robot;
  meta["protocol"] = EnumToString(set.env.protocol);
  meta["seed"] = set.seed;
  meta["expert_checksum"] = set.expert_checksum;
  meta["expert_path"] = set.expert_path;
  meta["env"] = SaveOptions(set.env);
  meta["software_version"] = SoftwareVersion();
  meta["mujoco_version"] = sim::MujocoVersion();
  meta["rewards_known"] = set.rewards_known;
  if (!set.provenance.empty()) meta["provenance"] = YAML::Load(set.provenance);
  meta["transitions"] = set.transitions();
  meta["episodes"] = static_cast<int64_t>(set.episodes.size());
  return EmitYaml(meta);
}

DemoSet Record(const sim::EnvOptions& options, FullStatePolicy& policy, int64_t transitions, uint64_t seed,
               const std::function<void(int64_t)>& progress) {
  COPYCAT_CHECK_ARG(transitions >= 1, "record: transitions is ", transitions, "; expected >= 1");
  sim::Env env(options);
  DemoSet set;
  set.env = options;
  set.seed = seed;
  const int np = env.obs_dim(sim::ObsMode::kPositions), nf = env.obs_dim(sim::ObsMode::kFull);
  const int nu = env.action_dim(), limit = env.timing().max_episode_steps;
  std::vector<double> a(nu);
  for (uint64_t e = 0; set.transitions() < transitions; ++e) {
    env.Reset(MixSeed(seed, e));
    Episode ep;
    ep.positions.resize(np, limit);
    ep.full.resize(nf, limit);
    ep.actions.resize(nu, limit);
    ep.rewards.resize(limit);
    int t = 0;
    for (;; ++t) {
      env.Observe(sim::ObsMode::kPositions, ep.positions.col(t).data());
      env.Observe(sim::ObsMode::kFull, ep.full.col(t).data());
      policy.Act(ep.full.col(t).data(), a.data());
      for (int i = 0; i < nu; ++i) {
        COPYCAT_CHECK_ARG(std::isfinite(a[i]), "record: the expert produced a non-finite action[", i,
                          "] at episode ", e, " step ", t);
      }
      ep.actions.col(t) = Eigen::Map<const Eigen::VectorXd>(a.data(), nu);
      const sim::StepResult r = env.Step(a);
      ep.rewards[t] = r.reward;
      if (r.done()) {
        ep.terminated = r.terminated;
        break;
      }
    }
    const int len = t + 1;
    ep.positions.conservativeResize(np, len);
    ep.full.conservativeResize(nf, len);
    ep.actions.conservativeResize(nu, len);
    ep.rewards.conservativeResize(len);
    set.episodes.push_back(std::move(ep));
    if (progress) progress(set.transitions());
  }
  return set;
}

DemoSet FirstEpisodes(const DemoSet& set, int64_t transitions) {
  DemoSet out = set;
  out.episodes.clear();
  int64_t n = 0;
  for (const Episode& e : set.episodes) {
    if (n >= transitions) break;
    out.episodes.push_back(e);
    n += e.length();
  }
  return out;
}

}  // namespace copycat::data
