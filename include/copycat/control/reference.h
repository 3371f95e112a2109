// A scripted reference for a robot file's joints and the PD law that tracks it: the stand-in
// for a teleoperator in tests and examples (scripted_expert, issue 39). Per joint, either a
// sinusoid offset + amplitude sin(2 pi f t + phase) or waypoints (times, positions), linear
// between them and held after the last. The command of each commanded actuator follows its
// kind: position -> the target; velocity -> kp (target - q); effort -> kp (target - q) - kd qdot.
// A commanded joint without a reference is held where it is (target = q).
//
//   reference:
//     kp: 2.0
//     kd: 0.2
//     joints:
//       - {joint: shoulder, amplitude: 0.6, frequency_hz: 0.5}
//       - {joint: elbow, times: [0, 1, 2], positions: [0, 0.8, 0]}
//       - {joint: wrist, offset: 0, kp: 0.2, kd: 0.01}   # its own gains
#pragma once

#include <string>
#include <vector>

#include "copycat/common/options.h"
#include "copycat/sim/robot_file.h"

namespace copycat::control {

struct JointReference {
  std::string joint;
  double offset = 0, amplitude = 0, frequency_hz = 0, phase = 0;  // the sinusoid
  std::vector<double> times, positions;                           // or waypoints (times ascending)
  // This joint's gains; below 0: the reference's (a light wrist needs far smaller ones than a
  // shoulder: with the command held for a control period, kd x period / inertia above about 2
  // makes the damping itself oscillate).
  double kp = -1, kd = -1;
  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("joint", self.joint);
    v("kp", self.kp);
    v("kd", self.kd);
    v("offset", self.offset);
    v("amplitude", self.amplitude);
    v("frequency_hz", self.frequency_hz);
    v("phase", self.phase);
    v("times", self.times);
    v("positions", self.positions);
  }
  double Target(double t) const;
};

struct Reference {
  double kp = 2.0, kd = 0.2;
  std::vector<JointReference> joints;
  template <typename Self, typename V>
  static void Fields(Self& self, V& v) {
    v("kp", self.kp);
    v("kd", self.kd);
    v("joints", self.joints);
  }
  void Validate() const;
};

// Reads a `reference:` file; InvalidArgument naming the file and the key.
Reference LoadReference(const std::string& path);

// The PD tracker of `reference` for the commanded actuators of `robot`; `joints` are the joints
// they drive (sim::CommandJoints). InvalidArgument naming a reference joint that no command drives.
class ReferenceTracker {
 public:
  ReferenceTracker(const sim::RobotFile& robot, std::vector<std::string> joints, Reference reference);
  // The target of each commanded joint at t, given each one's position q.
  std::vector<double> Targets(double t, const std::vector<double>& q) const;
  // The command at t from the commanded joints' positions and velocities (their order).
  std::vector<double> Command(double t, const std::vector<double>& q, const std::vector<double>& qdot) const;
  const std::vector<std::string>& joints() const { return joints_; }

 private:
  std::vector<sim::CommandKind> kinds_;
  std::vector<std::string> joints_;
  std::vector<int> ref_;             // per command, its entry in reference_.joints (-1: none)
  std::vector<double> kp_, kd_;      // per command
  Reference reference_;
};

}  // namespace copycat::control
