#include "copycat_ros/conversions.h"

#include <utility>

namespace copycat_ros {

copycat_imitation::Observation ObservationMsg(uint32_t episode, uint32_t step, std::vector<double> positions,
                                              const ros::Time& stamp) {
  copycat_imitation::Observation msg;
  msg.header.stamp = stamp;
  msg.episode = episode;
  msg.step = step;
  msg.positions = std::move(positions);
  return msg;
}

copycat_imitation::FullState FullStateMsg(uint32_t episode, uint32_t step, std::vector<double> observation,
                                          const ros::Time& stamp) {
  copycat_imitation::FullState msg;
  msg.header.stamp = stamp;
  msg.episode = episode;
  msg.step = step;
  msg.observation = std::move(observation);
  return msg;
}

copycat_imitation::Action ActionMsg(uint32_t episode, uint32_t step, std::vector<double> action,
                                    const ros::Time& stamp) {
  copycat_imitation::Action msg;
  msg.header.stamp = stamp;
  msg.episode = episode;
  msg.step = step;
  msg.action = std::move(action);
  return msg;
}

copycat_imitation::StepInfo StepInfoMsg(uint32_t episode, uint32_t step, double reward, bool terminated,
                                        bool truncated, const ros::Time& stamp) {
  copycat_imitation::StepInfo msg;
  msg.header.stamp = stamp;
  msg.episode = episode;
  msg.step = step;
  msg.reward = reward;
  msg.terminated = terminated;
  msg.truncated = truncated;
  return msg;
}

}  // namespace copycat_ros
