#include "copycat_ros/recording.h"

#include <ros/exception.h>
#include <rosbag/view.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Empty.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_msgs/Header.h>
#include <trajectory_msgs/JointTrajectory.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "copycat/common/check.h"
#include "copycat/common/options.h"
#include "copycat/common/yaml_text.h"
#include "copycat/sim/env.h"
#include "copycat/sim/robot_file.h"
#include "copycat_ros/demo_bag.h"
#include "copycat_ros/message_bounds.h"
#include "copycat_ros/standard_io.h"

namespace copycat_ros {

using copycat::InvalidArgument;
using copycat::Join;
using copycat::StrCat;

namespace {

template <typename M>
std::string TypeOf() {
  return ros::message_traits::DataType<M>::value();
}

// topic -> type of every connection in the bag, for the errors.
std::map<std::string, std::string> Topics(rosbag::Bag& bag) {
  std::map<std::string, std::string> out;
  rosbag::View all(bag);
  for (const rosbag::ConnectionInfo* c : all.getConnections()) out[c->topic] = c->datatype;
  return out;
}

std::string TopicList(const std::map<std::string, std::string>& topics) {
  std::vector<std::string> items;
  for (const auto& [t, type] : topics) items.push_back(t + " (" + type + ")");
  return items.empty() ? std::string("none") : Join(items);
}

std::string WithoutSlash(const std::string& t) { return !t.empty() && t[0] == '/' ? t.substr(1) : t; }

// The topic's type, checked against the types it may have. `rosbag record joint_states` stores
// the topic as given, without the slash that `rosbag record /joint_states` keeps: a name
// matches either way. `topic` becomes the bag's own spelling.
std::string Resolve(const std::string& bag_path, const std::map<std::string, std::string>& topics,
                    std::string* topic, const char* role, const std::vector<std::string>& types) {
  const std::string want = Join(types, " or ");
  auto it = topics.begin();
  for (; it != topics.end(); ++it) {
    if (WithoutSlash(it->first) == WithoutSlash(*topic)) break;
  }
  if (it == topics.end()) {
    throw InvalidArgument(StrCat("bag '", bag_path, "': no ", role, " topic '", *topic, "' (", want,
                                 "); the bag has: ", TopicList(topics)));
  }
  *topic = it->first;
  for (const auto& t : types) {
    if (it->second == t) return t;
  }
  throw InvalidArgument(StrCat("bag '", bag_path, "': ", role, " topic '", *topic, "' holds ", it->second,
                               "; expected ", want));
}

// The message as M, or InvalidArgument naming the topic and what it holds: a connection of
// another type or another definition (md5) on the topic yields no message at all.
template <typename M>
boost::shared_ptr<M> Read(const rosbag::MessageInstance& m, const std::string& bag_path) {
  boost::shared_ptr<M> msg = m.instantiate<M>();
  if (msg) return msg;
  throw InvalidArgument(StrCat("bag '", bag_path, "': a message on '", m.getTopic(), "' holds ",
                               m.getDataType(), " with definition md5 ", m.getMD5Sum(), "; expected ",
                               TypeOf<M>(), " (md5 ", ros::message_traits::MD5Sum<M>::value(), ")"));
}

}  // namespace

RecordingImport ImportRecording(const std::string& bag_path, const std::string& robot_file,
                                copycat::data::ImportOptions options) {
  namespace sim = copycat::sim;
  namespace data = copycat::data;
  const sim::RobotFile robot = sim::LoadRobotFile(robot_file);
  sim::EnvOptions env;
  env.robot_file = std::filesystem::absolute(robot_file).lexically_normal().string();
  const sim::Env probe(env);
  const mjModel& model = *probe.model();
  if (!(options.align.period_s > 0)) options.align.period_s = probe.timing().dt_s;
  const data::JointStateDecoder decoder(robot, model);
  const TrajectoryLayout layout = MakeTrajectoryLayout(robot, model);
  const size_t nu = robot.command.size();

  rosbag::Bag bag;
  OpenBagForReading(bag_path, &bag);
  RecordingImport out;
  data::StampedStream state(options.state_topic, decoder.dim()),
      command(options.command_topic, static_cast<int>(nu));
  std::vector<double> markers;
  std::string marker_type;
  int64_t messages = 0;
  try {
    const auto topics = Topics(bag);
    Resolve(bag_path, topics, &options.state_topic, "state", {TypeOf<sensor_msgs::JointState>()});
    out.command_type =
        Resolve(bag_path, topics, &options.command_topic, "command",
                {TypeOf<std_msgs::Float64MultiArray>(), TypeOf<trajectory_msgs::JointTrajectory>()});
    if (!options.marker_topic.empty()) {
      marker_type =
          Resolve(bag_path, topics, &options.marker_topic, "marker",
                  {TypeOf<std_msgs::Bool>(), TypeOf<std_msgs::Empty>(), TypeOf<std_msgs::Header>()});
    }
    std::vector<std::string> wanted = {options.state_topic, options.command_topic};
    if (!options.marker_topic.empty()) wanted.push_back(options.marker_topic);
    rosbag::View view(bag, rosbag::TopicQuery(wanted));
    std::vector<double> values(static_cast<size_t>(decoder.dim()));
    std::vector<double> u;
    std::string why;
    for (const rosbag::MessageInstance& m : view) {
      ++messages;
      const double receive = m.getTime().toSec();
      const std::string& topic = m.getTopic();
      MessageBounds bounds(bag_path, m);
      if (topic == options.state_topic) {
        CheckJointStateBounds(bounds);
        const auto js = Read<sensor_msgs::JointState>(m, bag_path);
        ++out.state_messages;
        const double stamp = js->header.stamp.isZero() ? receive : js->header.stamp.toSec();
        switch (DecodeJointState(*js, decoder, values.data(), &why)) {
          case data::JointStateDecoder::Result::kGood:
            state.Add(stamp, receive, values.data());
            break;
          case data::JointStateDecoder::Result::kBad:
            state.AddBad(stamp, receive, why);
            break;
          case data::JointStateDecoder::Result::kIgnored:
            ++out.ignored_state_messages;
            break;
        }
      } else if (topic == options.command_topic) {
        ++out.command_messages;
        bool ok = false;
        double stamp = receive - options.command_delay_s;
        if (out.command_type == TypeOf<std_msgs::Float64MultiArray>()) {
          CheckFloat64ArrayBounds(bounds);
          ok = CommandFromArray(*Read<std_msgs::Float64MultiArray>(m, bag_path), nu, &u, &why);
        } else {
          CheckJointTrajectoryBounds(bounds);
          const auto traj = Read<trajectory_msgs::JointTrajectory>(m, bag_path);
          if (!traj->header.stamp.isZero()) stamp = traj->header.stamp.toSec();
          ok = CommandFromTrajectory(*traj, layout, &u, &why);
        }
        if (ok) {
          command.Add(stamp, receive, u.data());
        } else {
          command.AddBad(stamp, receive, why);
        }
      } else {
        ++out.marker_messages;
        double at = receive;
        if (marker_type == TypeOf<std_msgs::Header>()) {
          bounds.Header();
          bounds.End();
          const auto h = Read<std_msgs::Header>(m, bag_path);
          if (!h->stamp.isZero()) at = h->stamp.toSec();
        }
        markers.push_back(at);
      }
    }
  } catch (const rosbag::BagException& e) {
    throw InvalidArgument(
        StrCat("bag '", bag_path, "': read failed after ", messages, " messages: ", e.what()));
  } catch (const ros::Exception& e) {
    throw InvalidArgument(
        StrCat("bag '", bag_path, "': message ", messages, " cannot be deserialized: ", e.what()));
  }

  const std::vector<data::AlignedEpisode> episodes =
      data::Align(state, command, markers, options.align, &out.report);
  // Commands without a stamp are placed by their receive time: the state's stamps must be on
  // that clock too, or every pair would be off by the difference.
  const double offset = out.report.state_delay_s;
  COPYCAT_CHECK_ARG(out.command_type != TypeOf<std_msgs::Float64MultiArray>() || !(std::abs(offset) > 1.0),
                    "bag '", bag_path, "': the JointState stamps on '", options.state_topic, "' are ", offset,
                    " s from the bag's receive times (the median), so they are on another clock than the "
                    "commands on '",
                    options.command_topic,
                    "', which carry no stamp and are placed by their receive time. Record on one clock (with "
                    "use_sim_time set when the robot publishes sim time)");
  // The provenance: the source, the options and the report.
  YAML::Node p = YAML::Load(out.report.Yaml(options.align));
  p["source"]["bag"] = std::filesystem::absolute(bag_path).lexically_normal().string();
  p["source"]["state_topic"] = options.state_topic;
  p["source"]["command_topic"] = options.command_topic;
  p["source"]["command_type"] = out.command_type;
  p["source"]["marker_topic"] = options.marker_topic;
  p["source"]["state_messages"] = out.state_messages;
  p["source"]["ignored_state_messages"] = out.ignored_state_messages;
  p["source"]["command_messages"] = out.command_messages;
  p["source"]["marker_messages"] = out.marker_messages;
  // The streams' mean rates over the recording (messages per second of receive time).
  const auto rate = [](const data::StampedStream& x) {
    return x.size() >= 2 ? static_cast<double>(x.size() - 1) / (x.receive(x.size() - 1) - x.receive(0)) : 0.0;
  };
  p["source"]["state_rate_hz"] = rate(state);
  p["source"]["command_rate_hz"] = rate(command);
  p["options"]["command_delay_s"] = options.command_delay_s;
  p["robot_file"]["path"] = env.robot_file;
  p["robot_file"]["text"] = sim::RobotFileYaml(robot);
  out.set = data::MakeRecordedDemos(episodes, env, decoder.obs_dim(), "", &out.out_of_limits);
  p["out_of_limits"] = out.out_of_limits;
  out.set.provenance = copycat::EmitYaml(p);
  out.options = options;

  if (out.set.episodes.empty()) {
    const auto& r = out.report;
    std::string why;
    if (out.state_messages == 0 || out.command_messages == 0) {
      why = StrCat(out.state_messages, " state and ", out.command_messages, " command messages");
    } else if (state.size() == 0) {
      why = StrCat("every one of the ", out.state_messages,
                   " JointState messages names none of the observed joints (", Join(robot.observe), ")");
    } else {
      why = StrCat(r.drops.size(), " samples dropped",
                   r.drops.empty() ? ""
                                   : StrCat(" (first: ", r.drops[0].topic, " at ", r.drops[0].time_s,
                                            " s: ", r.drops[0].why, ")"),
                   ", ", r.short_episodes, " episodes shorter than ", options.align.min_ticks, " ticks, ",
                   r.gaps, " gaps over ", options.align.max_gap_s, " s, ", r.restarts,
                   " restarts; do the state's stamps and the command's times overlap? (state delay ",
                   r.state_delay_s, " s: header stamps and the bag's receive times must share a clock)");
    }
    throw InvalidArgument(
        StrCat("bag '", bag_path, "': no usable episode for robot '", robot.name, "': ", why));
  }
  return out;
}

}  // namespace copycat_ros
