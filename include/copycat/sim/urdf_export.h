// URDF description of a compiled MuJoCo model, so robot_state_publisher, rviz and the
// JointState names line up with the simulator. The shipped models/urdf/*.urdf files are
// this function's output (a test keeps them equal).
//
// Mapping: a link per body, named BodyFrameName(); each hinge/slide joint becomes a
// revolute/continuous/prismatic joint about its MuJoCo anchor (virtual links "<body>__<joint>"
// chain several joints of one body); a free joint becomes a floating joint from "world".
// Joint values are MuJoCo's raw qpos (joint origins absorb `ref`). Inertials come from the
// compiled model. Each body's geoms become <visual> elements in their colours, so RViz draws
// the robot (URDF has no capsule: a cylinder with a sphere on each end); no collision
// geometry is emitted.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

namespace copycat::sim {

// The body's name, or "body<id>" for an unnamed body; "world" for body 0.
std::string BodyFrameName(const mjModel& m, int body);

std::string ExportUrdf(const mjModel& m, const std::string& robot_name);

// A frame of the URDF in the world: a body, or a joint's virtual link.
struct LinkPose {
  std::string name;
  double pos[3];
  double quat[4];  // w, x, y, z
};
// The world poses of every URDF link at the state in `d` (after mj_kinematics): each body's
// (d.xpos/xquat) and each virtual link "<body>__<joint>" (the frame after that joint's motion,
// at its anchor; a free joint's link is the body itself). What sim_node puts on tf.
std::vector<LinkPose> UrdfLinkPoses(const mjModel& m, const mjData& d);

// The links robot_state_publisher cannot compute from joint_states, those after a free or
// ball joint, each as a pose relative to its URDF parent link (`parent`). With these on tf
// and robot_state_publisher on sim_node's joint_states, every link resolves.
struct ParentedPose {
  std::string parent;
  LinkPose link;
};
std::vector<ParentedPose> FloatingLinkPoses(const mjModel& m, const mjData& d);

}  // namespace copycat::sim
