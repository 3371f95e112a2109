// roscpp sizes a message's arrays from their length fields before it checks that the bytes are
// there: a 1 KB message in a crafted bag can make it allocate gigabytes (scripts/fuzz.sh found
// it). The readers of bags check a message's serialized layout against its own size with this
// walker before they deserialize it.
#pragma once

#include <rosbag/message_instance.h>

#include <cstdint>
#include <string>
#include <vector>

namespace copycat_ros {

class MessageBounds {
 public:
  // The serialized bytes of `m` (a bag's message), named in errors by `bag` and its topic.
  MessageBounds(const std::string& bag, const rosbag::MessageInstance& m);

  // Each consumes its field, or throws InvalidArgument("bag '<bag>': a <topic> message's <what>
  // runs past its N bytes; not a valid bag").
  void Bytes(uint64_t n, const char* what);
  void Header();                      // std_msgs/Header: seq, stamp, frame_id
  void String(const char* what);      // uint32 length + bytes
  void Strings(const char* what);     // string[]
  void Float64s(const char* what);    // float64[]
  uint32_t Length(const char* what);  // an array's length field
  // Everything read: the message must end here (else it is not the type it claims).
  void End();

 private:
  [[noreturn]] void Fail(const char* what) const;
  std::string bag_, topic_;
  std::vector<uint8_t> buf_;
  size_t at_ = 0;
};

// The layouts of the standard messages a recording is read from.
void CheckJointStateBounds(MessageBounds& b);       // sensor_msgs/JointState
void CheckFloat64ArrayBounds(MessageBounds& b);     // std_msgs/Float64MultiArray
void CheckJointTrajectoryBounds(MessageBounds& b);  // trajectory_msgs/JointTrajectory

}  // namespace copycat_ros
