#include "copycat_ros/message_bounds.h"

#include <ros/serialization.h>

#include <cstring>

#include "copycat/common/check.h"

namespace copycat_ros {

MessageBounds::MessageBounds(const std::string& bag, const rosbag::MessageInstance& m)
    : bag_(bag), topic_(m.getTopic()), buf_(m.size()) {
  ros::serialization::OStream os(buf_.data(), static_cast<uint32_t>(buf_.size()));
  m.write(os);
}

void MessageBounds::Fail(const char* what) const {
  throw copycat::InvalidArgument(copycat::StrCat("bag '", bag_, "': a ", topic_, " message's ", what,
                                                 " runs past its ", buf_.size(), " bytes; not a valid bag"));
}

void MessageBounds::Bytes(uint64_t n, const char* what) {
  if (n > buf_.size() - at_) Fail(what);
  at_ += n;
}

uint32_t MessageBounds::Length(const char* what) {
  Bytes(4, what);
  uint32_t n;
  std::memcpy(&n, buf_.data() + at_ - 4, 4);
  return n;
}

void MessageBounds::Header() {
  Bytes(12, "header");
  String("frame_id");
}

void MessageBounds::String(const char* what) { Bytes(Length(what), what); }

void MessageBounds::Strings(const char* what) {
  const uint32_t n = Length(what);
  // Each string needs at least its 4-byte length: a count the bytes cannot hold is refused
  // before the loop, not after billions of iterations.
  if (uint64_t{4} * n > buf_.size() - at_) Fail(what);
  for (uint32_t i = 0; i < n; ++i) String(what);
}

void MessageBounds::Float64s(const char* what) { Bytes(uint64_t{8} * Length(what), what); }

void MessageBounds::End() {
  if (at_ != buf_.size()) {
    throw copycat::InvalidArgument(copycat::StrCat("bag '", bag_, "': a ", topic_, " message has ",
                                                   buf_.size() - at_,
                                                   " bytes after its last field; not a valid bag"));
  }
}

void CheckJointStateBounds(MessageBounds& b) {
  b.Header();
  b.Strings("name");
  b.Float64s("position");
  b.Float64s("velocity");
  b.Float64s("effort");
  b.End();
}

void CheckFloat64ArrayBounds(MessageBounds& b) {
  const uint32_t dims = b.Length("layout.dim");
  for (uint32_t i = 0; i < dims; ++i) {
    b.String("layout.dim label");
    b.Bytes(8, "layout.dim size and stride");
  }
  b.Bytes(4, "layout.data_offset");
  b.Float64s("data");
  b.End();
}

void CheckJointTrajectoryBounds(MessageBounds& b) {
  b.Header();
  b.Strings("joint_names");
  const uint32_t points = b.Length("points");
  for (uint32_t i = 0; i < points; ++i) {
    b.Float64s("point positions");
    b.Float64s("point velocities");
    b.Float64s("point accelerations");
    b.Float64s("point effort");
    b.Bytes(8, "point time_from_start");
  }
  b.End();
}

}  // namespace copycat_ros
