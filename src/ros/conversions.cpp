#include "copycat_ros/conversions.h"

namespace copycat_ros {

copycat_imitation::Observation MakeObservationMsg(const copycat::sim::Env& env, uint32_t episode,
                                                  const ros::Time& stamp) {
  copycat_imitation::Observation msg;
  msg.header.stamp = stamp;
  msg.episode = episode;
  msg.step = static_cast<uint32_t>(env.episode_step());
  msg.positions = env.Observe(copycat::sim::ObsMode::kPositions);
  return msg;
}

copycat_imitation::FullState MakeFullStateMsg(const copycat::sim::Env& env, uint32_t episode,
                                              const ros::Time& stamp) {
  copycat_imitation::FullState msg;
  msg.header.stamp = stamp;
  msg.episode = episode;
  msg.step = static_cast<uint32_t>(env.episode_step());
  msg.observation = env.Observe(copycat::sim::ObsMode::kFull);
  return msg;
}

copycat_imitation::StepInfo MakeStepInfoMsg(const copycat::sim::StepResult& result, uint32_t episode,
                                            uint32_t step, const ros::Time& stamp) {
  copycat_imitation::StepInfo msg;
  msg.header.stamp = stamp;
  msg.episode = episode;
  msg.step = step;
  msg.reward = result.reward;
  msg.terminated = result.terminated;
  msg.truncated = result.truncated;
  return msg;
}

}  // namespace copycat_ros
