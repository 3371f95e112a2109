// Shared helpers for the sim tests.
#pragma once

#include <string>
#include <vector>

#include "copycat/common/rng.h"
#include "copycat/sim/env.h"

namespace copycat::sim::testing {

inline EnvOptions Options(const std::string& robot, Protocol protocol = Protocol::kPaper) {
  EnvOptions o;
  o.robot = robot;
  o.protocol = protocol;
  return o;
}

inline std::vector<double> RandomAction(const Env& env, Rng& rng) {
  std::vector<double> a(env.action_dim());
  for (int i = 0; i < env.action_dim(); ++i) a[i] = rng.Uniform(env.action_low(i), env.action_high(i));
  return a;
}

// Where the reference gym assets live (shared/ beside the checkout), or "" if absent.
std::string ReferenceAssetDir();

}  // namespace copycat::sim::testing
