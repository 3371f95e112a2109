// RAII ownership of MuJoCo models and data, and model loading that throws.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

namespace copycat::sim {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using UniqueMjModel = std::unique_ptr<mjModel, MjModelDeleter>;
using UniqueMjData = std::unique_ptr<mjData, MjDataDeleter>;
// A compiled model is read-only while stepping, so copies of an environment share one.
using SharedMjModel = std::shared_ptr<const mjModel>;

// Loads an MJCF (or URDF) file. Throws copycat::InvalidArgument naming the file when it is
// missing or MuJoCo cannot compile it (with MuJoCo's own message).
UniqueMjModel LoadMjModel(const std::string& path);

UniqueMjData MakeMjData(const mjModel* model);

// Routes MuJoCo's fatal errors to C++ exceptions and its warnings to stderr (never stdout,
// which carries machine-readable output). Idempotent; LoadMjModel calls it.
void InstallMujocoHandlers();

// "2.2.2"-style version string of the linked library.
std::string MujocoVersion();

}  // namespace copycat::sim
