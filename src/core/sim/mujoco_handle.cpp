#include "copycat/sim/mujoco_handle.h"

#include <cstdio>
#include <mutex>
#include <stdexcept>

#include "copycat/common/check.h"
#include "copycat/common/paths.h"

namespace copycat::sim {
namespace {

void ThrowOnMujocoError(const char* message) { throw std::runtime_error(StrCat("MuJoCo error: ", message)); }

void WarnToStderr(const char* message) { std::fprintf(stderr, "MuJoCo warning: %s\n", message); }

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = &ThrowOnMujocoError;
    mju_user_warning = &WarnToStderr;
  });
}

UniqueMjModel LoadMjModel(const std::string& path) {
  InstallMujocoHandlers();
  COPYCAT_CHECK_ARG(FileExists(path), "model file '", path,
                    "' does not exist; expected an MJCF or URDF file");
  char error[1024] = {0};
  mjModel* model = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  COPYCAT_CHECK_ARG(model != nullptr, "model file '", path, "' could not be loaded: ", error);
  if (error[0] != '\0') std::fprintf(stderr, "MuJoCo: %s: %s\n", path.c_str(), error);
  return UniqueMjModel(model);
}

UniqueMjData MakeMjData(const mjModel* model) {
  mjData* data = mj_makeData(model);
  if (data == nullptr) throw std::runtime_error("MuJoCo: mj_makeData failed");
  return UniqueMjData(data);
}

std::string MujocoVersion() {
  const int v = mj_version();
  return StrCat(v / 100, ".", (v / 10) % 10, ".", v % 10);
}

}  // namespace copycat::sim
