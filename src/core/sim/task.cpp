#include "copycat/sim/task.h"

#include <algorithm>
#include <cmath>

#include "copycat/common/check.h"
#include "copycat/sim/ant.h"
#include "copycat/sim/generic_task.h"
#include "copycat/sim/humanoid.h"
#include "copycat/sim/planar.h"
#include "copycat/sim/reacher.h"

namespace copycat::sim {

void Task::Bind(const mjModel& m) {
  COPYCAT_CHECK_ARG(m.nq == spec_.nq && m.nv == spec_.nv && m.nu == spec_.nu, spec_.name,
                    ": model has nq=", m.nq, " nv=", m.nv, " nu=", m.nu, "; expected nq=", spec_.nq,
                    " nv=", spec_.nv, " nu=", spec_.nu);
}

double Task::ForwardPosition(const mjModel&, const mjData&) const { return std::nan(""); }

void Task::ApplyCommand(const mjModel& m, const double* command, mjData& d) const {
  std::copy(command, command + m.nu, d.ctrl);
}

int Task::BodyId(const mjModel& m, const char* name) const {
  const int id = mj_name2id(&m, mjOBJ_BODY, name);
  COPYCAT_CHECK_ARG(id >= 0, spec_.name, ": model has no body named '", name, "'");
  return id;
}

const std::vector<std::string>& RobotNames() {
  static const std::vector<std::string> kNames = {"hopper", "walker2d", "half_cheetah",
                                                  "ant",    "humanoid", "reacher"};
  return kNames;
}

std::unique_ptr<Task> MakeTask(const std::string& robot) {
  if (robot == "hopper") return std::make_unique<HopperTask>();
  if (robot == "walker2d") return std::make_unique<Walker2dTask>();
  if (robot == "half_cheetah") return std::make_unique<HalfCheetahTask>();
  if (robot == "ant") return std::make_unique<AntTask>();
  if (robot == "humanoid") return std::make_unique<HumanoidTask>();
  if (robot == "reacher") return std::make_unique<ReacherTask>();
  std::string names;
  for (const auto& n : RobotNames()) names += (names.empty() ? "" : ", ") + n;
  throw InvalidArgument(StrCat("unknown robot '", robot, "'; expected one of: ", names));
}

double SumSquares(const double* x, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += x[i] * x[i];
  return s;
}

bool AllFinite(const double* x, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(x[i])) return false;
  }
  return true;
}

void CopyClipped(const double* x, int n, double low, double high, double* out) {
  for (int i = 0; i < n; ++i) out[i] = std::clamp(x[i], low, high);
}

std::unique_ptr<Task> MakeRobotFileTask(const std::string& robot_file) {
  return std::make_unique<GenericTask>(LoadRobotFile(robot_file));
}

}  // namespace copycat::sim
