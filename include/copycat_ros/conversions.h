// Conversions between core environment state and the package's messages.
#pragma once

#include <ros/time.h>

#include "copycat/sim/env.h"
#include "copycat_imitation/FullState.h"
#include "copycat_imitation/Observation.h"
#include "copycat_imitation/StepInfo.h"

namespace copycat_ros {

copycat_imitation::Observation MakeObservationMsg(const copycat::sim::Env& env, uint32_t episode,
                                                  const ros::Time& stamp);
copycat_imitation::FullState MakeFullStateMsg(const copycat::sim::Env& env, uint32_t episode,
                                              const ros::Time& stamp);
copycat_imitation::StepInfo MakeStepInfoMsg(const copycat::sim::StepResult& result, uint32_t episode,
                                            uint32_t step, const ros::Time& stamp);

}  // namespace copycat_ros
