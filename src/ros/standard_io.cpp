#include "copycat_ros/standard_io.h"

#include <cmath>

#include "copycat/common/check.h"

namespace copycat_ros {

using copycat::StrCat;
using copycat::sim::CommandKind;

bool AddJointState(const sensor_msgs::JointState& msg, double receive_time_s,
                   copycat::control::JointStateBuffer* buffer, std::string* why) {
  if (msg.position.size() != msg.name.size()) {
    if (why != nullptr)
      *why = StrCat("joint_states with ", msg.name.size(), " names but ", msg.position.size(), " positions");
    return false;
  }
  const double stamp = msg.header.stamp.isZero() ? receive_time_s : msg.header.stamp.toSec();
  return buffer->Add(stamp, msg.name, msg.position, why);
}

copycat::data::JointStateDecoder::Result DecodeJointState(const sensor_msgs::JointState& msg,
                                                          const copycat::data::JointStateDecoder& decoder,
                                                          double* out, std::string* why) {
  return decoder.Decode(msg.name, msg.position, msg.velocity, out, why);
}

std_msgs::Float64MultiArray CommandArrayMsg(const std::vector<double>& command) {
  std_msgs::Float64MultiArray m;
  m.layout.dim.resize(1);
  m.layout.dim[0].label = "command";
  m.layout.dim[0].size = static_cast<uint32_t>(command.size());
  m.layout.dim[0].stride = static_cast<uint32_t>(command.size());
  m.data = command;
  return m;
}

bool CommandFromArray(const std_msgs::Float64MultiArray& msg, size_t size, std::vector<double>* command,
                      std::string* why) {
  if (msg.data.size() != size) {
    if (why != nullptr) *why = StrCat("a command of ", msg.data.size(), " values; expected ", size);
    return false;
  }
  for (size_t i = 0; i < size; ++i) {
    if (!std::isfinite(msg.data[i])) {
      if (why != nullptr) *why = StrCat("command element ", i, " is ", msg.data[i]);
      return false;
    }
  }
  *command = msg.data;
  return true;
}

TrajectoryLayout MakeTrajectoryLayout(const copycat::sim::RobotFile& robot, const mjModel& model) {
  TrajectoryLayout l;
  l.joints = copycat::sim::CommandJoints(robot, model);
  for (const auto& c : robot.command) l.kinds.push_back(c.kind);
  return l;
}

namespace {
std::vector<double> trajectory_msgs::JointTrajectoryPoint::*FieldOf(CommandKind kind) {
  switch (kind) {
    case CommandKind::kPosition:
      return &trajectory_msgs::JointTrajectoryPoint::positions;
    case CommandKind::kVelocity:
      return &trajectory_msgs::JointTrajectoryPoint::velocities;
    default:
      return &trajectory_msgs::JointTrajectoryPoint::effort;
  }
}
}  // namespace

trajectory_msgs::JointTrajectory CommandTrajectoryMsg(const TrajectoryLayout& layout,
                                                      const std::vector<double>& command,
                                                      double time_from_start_s, const ros::Time& stamp) {
  COPYCAT_CHECK_ARG(command.size() == layout.joints.size(), "a command of ", command.size(),
                    " values for a trajectory of ", layout.joints.size(), " joints");
  trajectory_msgs::JointTrajectory t;
  t.header.stamp = stamp;
  t.joint_names = layout.joints;
  trajectory_msgs::JointTrajectoryPoint p;
  for (size_t i = 0; i < command.size(); ++i) {
    for (CommandKind kind : {CommandKind::kPosition, CommandKind::kVelocity, CommandKind::kEffort}) {
      // Every field the layout uses gets one value per joint (0 where that joint is of another kind).
      bool used = false;
      for (CommandKind k : layout.kinds) used = used || k == kind;
      if (used) (p.*FieldOf(kind)).push_back(layout.kinds[i] == kind ? command[i] : 0.0);
    }
  }
  p.time_from_start = ros::Duration(time_from_start_s);
  t.points.push_back(p);
  return t;
}

bool CommandFromTrajectory(const trajectory_msgs::JointTrajectory& msg, const TrajectoryLayout& layout,
                           std::vector<double>* command, std::string* why) {
  const auto refuse = [&](std::string reason) {
    if (why != nullptr) *why = std::move(reason);
    return false;
  };
  if (msg.points.empty()) return refuse("a joint trajectory with no point");
  const trajectory_msgs::JointTrajectoryPoint& p = msg.points[0];
  std::vector<double> out(layout.joints.size());
  for (size_t i = 0; i < layout.joints.size(); ++i) {
    size_t k = 0;
    while (k < msg.joint_names.size() && msg.joint_names[k] != layout.joints[i]) ++k;
    if (k == msg.joint_names.size())
      return refuse(StrCat("the joint trajectory lacks joint '", layout.joints[i], "'"));
    const std::vector<double>& field = p.*FieldOf(layout.kinds[i]);
    if (field.size() != msg.joint_names.size()) {
      return refuse(StrCat("the trajectory's first point has ", field.size(), " ",
                           copycat::EnumToString(layout.kinds[i]), " values for ", msg.joint_names.size(),
                           " joints"));
    }
    if (!std::isfinite(field[k])) return refuse(StrCat("joint '", layout.joints[i], "' has ", field[k]));
    out[i] = field[k];
  }
  *command = out;
  return true;
}

}  // namespace copycat_ros
