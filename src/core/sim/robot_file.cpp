#include "copycat/sim/robot_file.h"

#include <cmath>
#include <filesystem>
#include <set>

#include "copycat/common/check.h"
#include "copycat/common/paths.h"
#include "copycat/common/yaml_text.h"

namespace copycat::sim {
namespace {

std::string Names(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "(none)" : out;
}

std::vector<std::string> ObjectNames(const mjModel& m, mjtObj type, int count) {
  std::vector<std::string> out;
  for (int i = 0; i < count; ++i) {
    const char* n = mj_id2name(&m, type, i);
    if (n != nullptr && n[0] != '\0') out.push_back(n);
  }
  return out;
}

// "robot file 'f': robot.<key>"
std::string Where(const RobotFile& r, const std::string& key) {
  return StrCat("robot file '", r.source.empty() ? "(text)" : r.source, "': robot.", key);
}

void CheckBody(const RobotFile& r, const mjModel& m, const std::string& key, const std::string& body) {
  COPYCAT_CHECK_ARG(mj_name2id(&m, mjOBJ_BODY, body.c_str()) >= 0, Where(r, key), ": the model has no body '",
                    body, "'; its bodies: ", Names(ObjectNames(m, mjOBJ_BODY, m.nbody)));
}

void CheckSite(const RobotFile& r, const mjModel& m, const std::string& key, const std::string& site) {
  COPYCAT_CHECK_ARG(mj_name2id(&m, mjOBJ_SITE, site.c_str()) >= 0, Where(r, key), ": the model has no site '",
                    site, "'; its sites: ", Names(ObjectNames(m, mjOBJ_SITE, m.nsite)));
}

int CheckJoint(const RobotFile& r, const mjModel& m, const std::string& key, const std::string& joint) {
  const int id = mj_name2id(&m, mjOBJ_JOINT, joint.c_str());
  COPYCAT_CHECK_ARG(id >= 0, Where(r, key), ": the model has no joint '", joint,
                    "'; its hinge and slide joints: ", Names(ObservableJoints(m)));
  COPYCAT_CHECK_ARG(
      m.jnt_type[id] == mjJNT_HINGE || m.jnt_type[id] == mjJNT_SLIDE, Where(r, key), ": joint '", joint,
      "' is a ", m.jnt_type[id] == mjJNT_FREE ? "free" : "ball",
      " joint; expected a hinge or slide joint (one position each): ", Names(ObservableJoints(m)));
  return id;
}

}  // namespace

bool RobotTaskSpec::Defined() const {
  return !forward_velocity.body.empty() || !site_distance.from.empty() || !site_distance.to.empty() ||
         control_cost != 0 || alive_bonus != 0 || !terminate_outside.empty();
}

void RobotFile::Validate() const {
  COPYCAT_CHECK_ARG(!name.empty(), Where(*this, "name"), ": empty; expected the robot's name");
  COPYCAT_CHECK_ARG(!model.empty(), Where(*this, "model"), ": empty; expected the MJCF or URDF file");
  COPYCAT_CHECK_ARG(!observe.empty(), Where(*this, "observe"),
                    ": empty; expected the joints whose positions the policy sees");
  COPYCAT_CHECK_ARG(!command.empty(), Where(*this, "command"),
                    ": empty; expected the actuators the policy commands");
  COPYCAT_CHECK_ARG(control_period_s >= 0 && std::isfinite(control_period_s),
                    Where(*this, "control_period_s"), " is ", control_period_s,
                    "; expected > 0 seconds, or 0 for the model's timestep");
  COPYCAT_CHECK_ARG(episode_steps >= 1, Where(*this, "episode_steps"), " is ", episode_steps,
                    "; expected >= 1");
  COPYCAT_CHECK_ARG(reset_noise >= 0 && std::isfinite(reset_noise), Where(*this, "reset_noise"), " is ",
                    reset_noise, "; expected >= 0");
  for (size_t i = 0; i < command.size(); ++i) {
    const CommandSpec& c = command[i];
    COPYCAT_CHECK_ARG(std::isfinite(c.low) && std::isfinite(c.high) && c.low < c.high,
                      Where(*this, StrCat("command[", i, "]")), " (", c.actuator, "): limits ", c.low, "..",
                      c.high, "; expected finite low < high");
  }
  const SiteDistanceTerm& d = task.site_distance;
  COPYCAT_CHECK_ARG(d.from.empty() == d.to.empty(), Where(*this, "task.site_distance"),
                    ": needs both `from` and `to` (or neither)");
  for (size_t i = 0; i < task.terminate_outside.size(); ++i) {
    const RangeTerm& t = task.terminate_outside[i];
    COPYCAT_CHECK_ARG(t.body.empty() != t.joint.empty(),
                      Where(*this, StrCat("task.terminate_outside[", i, "]")),
                      ": expected exactly one of `body` (its height) and `joint` (its position)");
    COPYCAT_CHECK_ARG(t.low < t.high, Where(*this, StrCat("task.terminate_outside[", i, "]")), ": range ",
                      t.low, "..", t.high, "; expected low < high");
  }
}

std::string RobotFile::ModelPath() const {
  namespace fs = std::filesystem;
  const fs::path m(model);
  if (m.is_absolute() || source.empty()) return model;
  return (fs::path(source).parent_path() / m).lexically_normal().string();
}

std::vector<std::string> ObservableJoints(const mjModel& m) {
  std::vector<std::string> out;
  for (int j = 0; j < m.njnt; ++j) {
    const char* n = mj_id2name(&m, mjOBJ_JOINT, j);
    if ((m.jnt_type[j] == mjJNT_HINGE || m.jnt_type[j] == mjJNT_SLIDE) && n != nullptr && n[0] != '\0') {
      out.push_back(n);
    }
  }
  return out;
}

double ControlPeriod(const RobotFile& r, const mjModel& m) {
  return r.control_period_s > 0 ? r.control_period_s : m.opt.timestep;
}

std::vector<std::string> CommandJoints(const RobotFile& r, const mjModel& m) {
  std::vector<std::string> out;
  for (const CommandSpec& c : r.command) {
    const int a = mj_name2id(&m, mjOBJ_ACTUATOR, c.actuator.c_str());
    COPYCAT_CHECK_ARG(a >= 0, Where(r, "command"), ": the model has no actuator '", c.actuator, "'");
    COPYCAT_CHECK_ARG(m.actuator_trntype[a] == mjTRN_JOINT, Where(r, "command"), ": actuator '", c.actuator,
                      "' drives a tendon or site, not a joint; a joint trajectory cannot name it");
    out.push_back(mj_id2name(&m, mjOBJ_JOINT, m.actuator_trnid[2 * a]));
  }
  return out;
}

std::vector<std::string> ActuatorNames(const mjModel& m) { return ObjectNames(m, mjOBJ_ACTUATOR, m.nu); }

CommandKind ActuatorKind(const mjModel& m, int a) {
  // <position>: bias = -kp * length; <velocity>: bias = -kv * velocity; <motor>: no bias.
  const mjtNum* bias = m.actuator_biasprm + a * mjNBIAS;
  if (m.actuator_biastype[a] == mjBIAS_AFFINE && bias[1] != 0) return CommandKind::kPosition;
  if (m.actuator_biastype[a] == mjBIAS_AFFINE && bias[2] != 0) return CommandKind::kVelocity;
  return CommandKind::kEffort;
}

void CheckRobotFile(const RobotFile& r, const mjModel& m) {
  r.Validate();
  if (r.control_period_s > 0) {
    const double steps = r.control_period_s / m.opt.timestep;
    COPYCAT_CHECK_ARG(std::llround(steps) >= 1 && std::abs(steps - std::llround(steps)) < 1e-6,
                      Where(r, "control_period_s"), " is ", r.control_period_s,
                      " s; expected a multiple of the model's timestep ", m.opt.timestep, " s");
  }
  std::set<std::string> seen;
  for (size_t i = 0; i < r.observe.size(); ++i) {
    CheckJoint(r, m, StrCat("observe[", i, "]"), r.observe[i]);
    COPYCAT_CHECK_ARG(seen.insert(r.observe[i]).second, Where(r, StrCat("observe[", i, "]")), ": joint '",
                      r.observe[i], "' is listed twice");
  }
  for (size_t i = 0; i < r.observe_velocities.size(); ++i) {
    CheckJoint(r, m, StrCat("observe_velocities[", i, "]"), r.observe_velocities[i]);
  }
  std::set<std::string> commanded;
  for (size_t i = 0; i < r.command.size(); ++i) {
    const CommandSpec& c = r.command[i];
    const std::string key = StrCat("command[", i, "]");
    const int a = mj_name2id(&m, mjOBJ_ACTUATOR, c.actuator.c_str());
    COPYCAT_CHECK_ARG(a >= 0, Where(r, key), ": the model has no actuator '", c.actuator,
                      "'; its actuators: ", Names(ActuatorNames(m)));
    COPYCAT_CHECK_ARG(commanded.insert(c.actuator).second, Where(r, key), ": actuator '", c.actuator,
                      "' is listed twice");
    const CommandKind kind = ActuatorKind(m, a);
    COPYCAT_CHECK_ARG(c.kind == kind, Where(r, key), ": actuator '", c.actuator, "' is a ",
                      EnumToString(kind), " actuator in the model, not ", EnumToString(c.kind));
    if (m.actuator_ctrllimited[a]) {
      const double lo = m.actuator_ctrlrange[2 * a], hi = m.actuator_ctrlrange[2 * a + 1];
      COPYCAT_CHECK_ARG(c.low >= lo - 1e-12 && c.high <= hi + 1e-12, Where(r, key), ": limits ", c.low, "..",
                        c.high, " of actuator '", c.actuator, "' leave its ctrlrange ", lo, "..", hi);
    }
  }
  const RobotTaskSpec& t = r.task;
  if (!t.forward_velocity.body.empty())
    CheckBody(r, m, "task.forward_velocity.body", t.forward_velocity.body);
  if (!t.site_distance.from.empty()) {
    CheckSite(r, m, "task.site_distance.from", t.site_distance.from);
    CheckSite(r, m, "task.site_distance.to", t.site_distance.to);
  }
  for (size_t i = 0; i < t.terminate_outside.size(); ++i) {
    const RangeTerm& range = t.terminate_outside[i];
    const std::string key = StrCat("task.terminate_outside[", i, "]");
    if (!range.body.empty()) {
      CheckBody(r, m, key + ".body", range.body);
    } else {
      CheckJoint(r, m, key + ".joint", range.joint);
    }
  }
}

RobotFile LoadRobotFile(const std::string& path) {
  COPYCAT_CHECK_ARG(FileExists(path), "robot file '", path, "' does not exist");
  RobotFile r;
  {
    // The options reader names the file and the key of an unknown key or a wrong type.
    YAML::Node root;
    try {
      root = YAML::LoadFile(path);
    } catch (const YAML::Exception& e) {
      throw InvalidArgument(StrCat("robot file '", path, "': malformed YAML: ", e.what()));
    }
    COPYCAT_CHECK_ARG(root.IsMap() && root["robot"] && root.size() == 1, "robot file '", path,
                      "': expected one top-level key, `robot:` (copycat robot init writes a starting file)");
    OptionsReader reader(root["robot"], StrCat("robot file '", path, "': robot"));
    RobotFile::Fields(r, reader);
    reader.Finish();
  }
  r.source = path;
  r.Validate();
  const std::string model_path = r.ModelPath();
  COPYCAT_CHECK_ARG(FileExists(model_path), Where(r, "model"), ": '", model_path, "' does not exist");
  UniqueMjModel model;
  try {
    model = LoadMjModel(model_path);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(StrCat(Where(r, "model"), ": MuJoCo refuses the model: ", e.what()));
  }
  CheckRobotFile(r, *model);
  return r;
}

std::string RobotFileYaml(const RobotFile& robot) {
  YAML::Node root;
  root["robot"] = OptionsWriter::ToNode(robot);
  // A file people edit: 15 significant digits (0.004, not 0.0040000000000000001); what it
  // holds are decimals someone wrote, or a timestep times a frame skip.
  YAML::Emitter em;
  em.SetDoublePrecision(15);
  em << root;
  return std::string(em.c_str()) + "\n";
}

RobotFile InitRobotFile(const std::string& model_path, const std::string& out_path, const std::string& name,
                        int frame_skip) {
  namespace fs = std::filesystem;
  COPYCAT_CHECK_ARG(frame_skip >= 1, "robot init: --frame-skip is ", frame_skip, "; expected >= 1");
  COPYCAT_CHECK_ARG(FileExists(model_path), "robot init: model '", model_path, "' does not exist");
  const UniqueMjModel m = LoadMjModel(model_path);
  RobotFile r;
  r.name = name.empty() ? fs::path(model_path).stem().string() : name;
  const fs::path out_dir = fs::absolute(fs::path(out_path)).parent_path();
  r.model = fs::absolute(fs::path(model_path)).lexically_normal().lexically_relative(out_dir).string();
  r.control_period_s = m->opt.timestep * frame_skip;
  r.observe = ObservableJoints(*m);
  COPYCAT_CHECK_ARG(!r.observe.empty(), "robot init: model '", model_path,
                    "' has no named hinge or slide joint to observe");
  for (int a = 0; a < m->nu; ++a) {
    const char* n = mj_id2name(m.get(), mjOBJ_ACTUATOR, a);
    COPYCAT_CHECK_ARG(n != nullptr && n[0] != '\0', "robot init: actuator ", a, " of '", model_path,
                      "' has no name; a robot file commands actuators by name");
    CommandSpec c;
    c.actuator = n;
    c.kind = ActuatorKind(*m, a);
    if (m->actuator_ctrllimited[a]) {
      c.low = m->actuator_ctrlrange[2 * a];
      c.high = m->actuator_ctrlrange[2 * a + 1];
    }
    r.command.push_back(c);
  }
  COPYCAT_CHECK_ARG(!r.command.empty(), "robot init: model '", model_path, "' has no actuator to command");
  r.source = out_path;
  CheckRobotFile(r, *m);
  return r;
}

}  // namespace copycat::sim
