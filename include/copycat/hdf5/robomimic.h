// Demonstrations in and out as robomimic's HDF5 layout (issue 40), in a library of its own
// (copycat_hdf5) so that only what reads or writes HDF5 links libhdf5.
//
//   data                    attrs total (samples over all demos), env_args (JSON: env_name,
//                           type, env_kwargs with the robot, protocol, control period and,
//                           for a robot file, its path), copycat_metadata (the bag's metadata)
//   data/demo_<i>           attrs num_samples, terminated (0/1)
//   data/demo_<i>/obs/<key> float64, num_samples x dim: one key per observed joint group
//                           (joint_positions, and joint_velocities where the robot file
//                           observes velocities)
//   data/demo_<i>/actions   float64, num_samples x action dim
//   data/demo_<i>/states    float64, num_samples x full-state dim (what the expert saw, or a
//                           recording's [qpos, qvel])
//   data/demo_<i>/rewards   float64, num_samples (only where the rewards are known)
//   data/demo_<i>/dones     int64, num_samples: 1 at the demo's last sample
//
// Every number is written as float64, so that a round trip is bit for bit.
#pragma once

#include <string>
#include <vector>

#include "copycat/data/demonstrations.h"

namespace copycat::hdf5 {

// The obs keys of an environment's observation, in its order, with their sizes.
struct ObsKey {
  std::string name;
  int dim = 0;
};
std::vector<ObsKey> ObsKeysOf(const sim::EnvOptions& env);

// Writes `set` to `path` (replacing it; through `<path>.partial`). InvalidArgument naming the
// file on any failure.
void WriteRobomimic(const data::DemoSet& set, const std::string& path);

// Reads `path` for `env` (its robot decides the observation size), taking the observation from
// `obs_keys` in that order (empty: ObsKeysOf(env)). InvalidArgument naming the file, the demo
// and the key for a missing group or key, a dataset of the wrong type, rank or width, demos of
// ragged lengths, a non-finite value, or a dataset larger than the file can hold.
data::DemoSet ReadRobomimic(const std::string& path, const sim::EnvOptions& env,
                            const std::vector<std::string>& obs_keys);

}  // namespace copycat::hdf5
