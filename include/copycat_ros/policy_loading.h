// Loading a policy checkpoint into a running node, for both forms of policy_node (~policy at
// start and the ~load_policy service, copycat_imitation/LoadPolicy): the file, its format and
// kind, and a probe of its action on a window before it may take control.
#pragma once

#include <memory>
#include <string>

#include "copycat/il/policy.h"
#include "copycat_imitation/LoadPolicy.h"

namespace copycat_ros {

struct LoadedPolicy {
  std::unique_ptr<copycat::il::Policy> policy;
  std::string checksum;  // of the checkpoint's bytes (what an Action's `source` carries)
};

// NOT_FOUND (no such file), CORRUPT (it does not load, with the reason) or INCOMPATIBLE (not an
// imitation policy) in `res`, or OK with *out set. Runs without any node lock: loading must not
// delay a tick.
void LoadPolicyCheckpoint(const std::string& path, copycat_imitation::LoadPolicy::Response* res,
                          LoadedPolicy* out);

// CORRUPT in `res` unless the policy's action on `window` is finite everywhere: a policy that
// would output NaN never takes control.
void ProbePolicy(const std::string& path, copycat::il::Policy& policy, const copycat::nn::Mat& window,
                 copycat_imitation::LoadPolicy::Response* res);

}  // namespace copycat_ros
