// The package's messages built from plain values: the one place that fills them, used by
// the demonstration bags and (later) the nodes.
#pragma once

#include <ros/time.h>

#include <vector>

#include "copycat_imitation/Action.h"
#include "copycat_imitation/FullState.h"
#include "copycat_imitation/Observation.h"
#include "copycat_imitation/StepInfo.h"

namespace copycat_ros {

copycat_imitation::Observation ObservationMsg(uint32_t episode, uint32_t step, std::vector<double> positions,
                                              const ros::Time& stamp);
copycat_imitation::FullState FullStateMsg(uint32_t episode, uint32_t step, std::vector<double> observation,
                                          const ros::Time& stamp);
copycat_imitation::Action ActionMsg(uint32_t episode, uint32_t step, std::vector<double> action,
                                    const ros::Time& stamp);
// `step` = actions taken in the episode so far (the step that produced this outcome + 1).
copycat_imitation::StepInfo StepInfoMsg(uint32_t episode, uint32_t step, double reward, bool terminated,
                                        bool truncated, const ros::Time& stamp);

}  // namespace copycat_ros
