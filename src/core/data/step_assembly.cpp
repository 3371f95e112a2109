#include "copycat/data/step_assembly.h"

#include <cmath>

#include "copycat/common/check.h"
#include "copycat/sim/env.h"

namespace copycat::data {

void StepAssembler::Observation(uint32_t episode, uint32_t step, std::vector<double> positions) {
  Parts& p = steps_[episode][step];
  p.positions = std::move(positions);
  p.have_obs = true;
}

void StepAssembler::FullState(uint32_t episode, uint32_t step, std::vector<double> full) {
  Parts& p = steps_[episode][step];
  p.full = std::move(full);
  p.have_full = true;
}

void StepAssembler::Action(uint32_t episode, uint32_t step, std::vector<double> action) {
  Parts& p = steps_[episode][step];
  p.action = std::move(action);
  p.have_action = true;
}

void StepAssembler::Outcome(uint32_t episode, uint32_t step, double reward, bool terminated, bool truncated) {
  Parts& p = steps_[episode][step];
  p.reward = reward;
  p.terminated = terminated;
  p.truncated = truncated;
  p.have_info = true;
}

std::vector<Episode> StepAssembler::Finish(const sim::EnvOptions& env, bool raw, const std::string& what,
                                           AssemblyReport* report) const {
  AssemblyReport local;
  AssemblyReport& r = report != nullptr ? *report : local;
  const sim::Env probe(env);
  const int np = probe.obs_dim(sim::ObsMode::kPositions), nf = probe.obs_dim(sim::ObsMode::kFull);
  const int nu = probe.action_dim();
  std::vector<Episode> out;
  for (const auto& [episode, records] : steps_) {
    const uint32_t n = static_cast<uint32_t>(records.size());
    const Parts& last = records.rbegin()->second;
    const bool finished = last.have_info && (last.terminated || last.truncated);
    if (!finished) {
      ++r.dropped_unfinished_episodes;
      continue;
    }
    if (raw && records.begin()->first != 0) {
      ++r.dropped_late_episodes;
      continue;
    }
    // A step lost (gap) or one of its four messages lost: a demonstration bag is corrupt; a
    // raw recording lost messages, and loses that episode (named in the report).
    std::string lost;
    if (records.rbegin()->first + 1 != n) {
      uint32_t missing = 0;
      while (records.count(missing)) ++missing;
      lost = StrCat("step ", missing, " is missing (", n, " steps, the last is step ",
                    records.rbegin()->first, ")");
    } else {
      for (const auto& [t, s] : records) {
        if (s.have_obs && s.have_full && s.have_action && s.have_info) continue;
        lost = StrCat("step ", t, " lacks its ",
                      !s.have_obs      ? "observation"
                      : !s.have_full   ? "full_state"
                      : !s.have_action ? "action"
                                       : "step_info");
        break;
      }
    }
    if (!lost.empty()) {
      COPYCAT_CHECK_ARG(raw, what, ": episode ", episode, " has gaps: ", lost,
                        "; a recording that drops messages needs larger queues (docs/ros.md)");
      ++r.dropped_incomplete_episodes;
      r.dropped.push_back(StrCat("episode ", episode, ": ", lost));
      continue;
    }
    Episode ep;
    ep.positions.resize(np, n);
    ep.full.resize(nf, n);
    ep.actions.resize(nu, n);
    ep.rewards.resize(n);
    for (const auto& [t, s] : records) {
      COPYCAT_CHECK_ARG(static_cast<int>(s.positions.size()) == np && static_cast<int>(s.full.size()) == nf &&
                            static_cast<int>(s.action.size()) == nu,
                        what, ": episode ", episode, " step ", t, " has sizes ", s.positions.size(), "/",
                        s.full.size(), "/", s.action.size(), "; expected ", np, "/", nf, "/", nu, " for ",
                        probe.options().robot);
      const uint32_t ep_index = episode, step_index = t;  // (a lambda cannot capture structured bindings)
      auto finite = [&](const std::vector<double>& v, const char* topic) {
        for (size_t i = 0; i < v.size(); ++i) {
          COPYCAT_CHECK_ARG(std::isfinite(v[i]), what, ": ", topic, " of episode ", ep_index, " step ",
                            step_index, " holds a non-finite value (", v[i], ") at element ", i);
        }
      };
      finite(s.positions, "observation");
      finite(s.full, "full_state");
      finite(s.action, "action");
      finite({s.reward}, "step_info reward");
      ep.positions.col(t) = Eigen::Map<const Eigen::VectorXd>(s.positions.data(), np);
      ep.full.col(t) = Eigen::Map<const Eigen::VectorXd>(s.full.data(), nf);
      ep.actions.col(t) = Eigen::Map<const Eigen::VectorXd>(s.action.data(), nu);
      ep.rewards[t] = s.reward;
    }
    ep.terminated = last.terminated;
    out.push_back(std::move(ep));
  }
  return out;
}

}  // namespace copycat::data
