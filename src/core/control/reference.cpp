#include "copycat/control/reference.h"

#include <algorithm>
#include <cmath>

#include "copycat/common/check.h"

namespace copycat::control {

double JointReference::Target(double t) const {
  if (times.empty()) return offset + amplitude * std::sin(2 * M_PI * frequency_hz * t + phase);
  if (t <= times.front()) return positions.front();
  if (t >= times.back()) return positions.back();
  const size_t k = static_cast<size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin());
  const double u = (t - times[k - 1]) / (times[k] - times[k - 1]);
  return positions[k - 1] + u * (positions[k] - positions[k - 1]);
}

void Reference::Validate() const {
  COPYCAT_CHECK_ARG(kp >= 0 && kd >= 0 && std::isfinite(kp) && std::isfinite(kd), "reference: kp ", kp,
                    " and kd ", kd, "; expected finite values >= 0");
  COPYCAT_CHECK_ARG(!joints.empty(), "reference.joints: empty; expected at least one joint to move");
  for (size_t i = 0; i < joints.size(); ++i) {
    const JointReference& j = joints[i];
    COPYCAT_CHECK_ARG(!j.joint.empty(), "reference.joints[", i, "]: no joint name");
    COPYCAT_CHECK_ARG(std::isfinite(j.kp) && std::isfinite(j.kd), "reference.joints[", i, "] (", j.joint,
                      "): kp ", j.kp, " and kd ", j.kd, "; expected finite values (below 0: the reference's)");
    COPYCAT_CHECK_ARG(j.times.size() == j.positions.size(), "reference.joints[", i, "] (", j.joint,
                      "): ", j.times.size(), " times but ", j.positions.size(), " positions");
    for (size_t k = 1; k < j.times.size(); ++k) {
      COPYCAT_CHECK_ARG(j.times[k] > j.times[k - 1], "reference.joints[", i, "] (", j.joint,
                        "): times must increase (", j.times[k - 1], " then ", j.times[k], ")");
    }
  }
}

Reference LoadReference(const std::string& path) { return LoadOptionsFile<Reference>(path, "reference"); }

ReferenceTracker::ReferenceTracker(const sim::RobotFile& robot, std::vector<std::string> joints,
                                   Reference reference)
    : joints_(std::move(joints)), reference_(std::move(reference)) {
  reference_.Validate();
  COPYCAT_CHECK_ARG(joints_.size() == robot.command.size(), "reference: ", joints_.size(), " joints for ",
                    robot.command.size(), " commands");
  for (const auto& c : robot.command) kinds_.push_back(c.kind);
  ref_.assign(joints_.size(), -1);
  kp_.assign(joints_.size(), reference_.kp);
  kd_.assign(joints_.size(), reference_.kd);
  for (size_t r = 0; r < reference_.joints.size(); ++r) {
    const JointReference& j = reference_.joints[r];
    const auto at = std::find(joints_.begin(), joints_.end(), j.joint);
    COPYCAT_CHECK_ARG(at != joints_.end(), "reference: joint '", j.joint,
                      "' is driven by none of the robot file's commands; they drive: ", Join(joints_));
    const size_t i = static_cast<size_t>(at - joints_.begin());
    ref_[i] = static_cast<int>(r);
    if (j.kp >= 0) kp_[i] = j.kp;
    if (j.kd >= 0) kd_[i] = j.kd;
  }
}

std::vector<double> ReferenceTracker::Targets(double t, const std::vector<double>& q) const {
  std::vector<double> out(joints_.size());
  for (size_t i = 0; i < joints_.size(); ++i) {
    out[i] = ref_[i] >= 0 ? reference_.joints[static_cast<size_t>(ref_[i])].Target(t) : q[i];
  }
  return out;
}

std::vector<double> ReferenceTracker::Command(double t, const std::vector<double>& q,
                                              const std::vector<double>& qdot) const {
  const std::vector<double> target = Targets(t, q);
  std::vector<double> c(joints_.size());
  for (size_t i = 0; i < joints_.size(); ++i) {
    switch (kinds_[i]) {
      case sim::CommandKind::kPosition:
        c[i] = target[i];
        break;
      case sim::CommandKind::kVelocity:
        c[i] = kp_[i] * (target[i] - q[i]);
        break;
      default:
        c[i] = kp_[i] * (target[i] - q[i]) - kd_[i] * qdot[i];
    }
  }
  return c;
}

}  // namespace copycat::control
