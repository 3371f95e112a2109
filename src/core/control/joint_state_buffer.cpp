#include "copycat/control/joint_state_buffer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "copycat/common/check.h"

namespace copycat::control {

JointStateBuffer::JointStateBuffer(std::vector<std::string> joints, double keep_s)
    : joints_(std::move(joints)),
      keep_s_(keep_s),
      current_(joints_.size(), std::nan("")),
      updated_(joints_.size(), -std::numeric_limits<double>::infinity()),
      missing_(joints_.size()) {
  COPYCAT_CHECK_ARG(!joints_.empty(), "joint state buffer: no joints to observe");
  COPYCAT_CHECK_ARG(keep_s >= 0, "joint state buffer: keep_s is ", keep_s, "; expected >= 0");
  for (size_t i = 0; i < joints_.size(); ++i) {
    COPYCAT_CHECK_ARG(index_.emplace(joints_[i], i).second, "joint state buffer: joint '", joints_[i],
                      "' is listed twice");
  }
}

bool JointStateBuffer::Add(double stamp_s, const std::vector<std::string>& names,
                           const std::vector<double>& positions, std::string* why) {
  const auto refuse = [&](std::string reason) {
    if (why != nullptr) *why = std::move(reason);
    return false;
  };
  if (names.size() != positions.size()) {
    return refuse(StrCat(names.size(), " names but ", positions.size(), " positions"));
  }
  if (!std::isfinite(stamp_s)) return refuse(StrCat("the stamp is ", stamp_s));
  std::vector<std::pair<size_t, double>> updates;
  for (size_t k = 0; k < names.size(); ++k) {
    const auto it = index_.find(names[k]);
    if (it == index_.end()) continue;
    if (!std::isfinite(positions[k])) {
      return refuse(StrCat("joint '", names[k], "' has position ", positions[k], " at ", stamp_s, " s"));
    }
    updates.emplace_back(it->second, positions[k]);
  }
  if (updates.empty()) return true;
  if (stamp_s < latest_) {
    return refuse(
        StrCat("stamp ", stamp_s, " s is before the latest one taken, ", latest_, " s (a late message)"));
  }
  latest_ = stamp_s;
  for (const auto& [i, x] : updates) {
    if (std::isnan(current_[i])) --missing_;
    current_[i] = x;
    updated_[i] = stamp_s;
  }
  if (missing_ > 0) return true;
  // Several messages at one stamp (partial publishers): one sample, the merged one.
  if (!samples_.empty() && samples_.back().stamp == stamp_s) {
    samples_.back().positions = current_;
  } else {
    samples_.push_back({stamp_s, current_});
  }
  while (samples_.size() > 1 && samples_[1].stamp <= stamp_s - keep_s_) samples_.pop_front();
  return true;
}

std::string JointStateBuffer::Missing() const {
  std::string out;
  for (size_t i = 0; i < joints_.size(); ++i) {
    if (std::isnan(current_[i])) out += (out.empty() ? "" : ", ") + joints_[i];
  }
  return out;
}

double JointStateBuffer::fresh_stamp() const { return *std::min_element(updated_.begin(), updated_.end()); }

std::string JointStateBuffer::Stalest() const {
  return joints_[static_cast<size_t>(std::min_element(updated_.begin(), updated_.end()) - updated_.begin())];
}

bool JointStateBuffer::At(double t_s, double* out) const {
  // The last sample with stamp <= t.
  const auto after = std::upper_bound(samples_.begin(), samples_.end(), t_s,
                                      [](double t, const Sample& s) { return t < s.stamp; });
  if (after == samples_.begin()) return false;
  const Sample& s = *(after - 1);
  std::copy(s.positions.begin(), s.positions.end(), out);
  return true;
}

bool JointStateBuffer::Window(double now_s, double period_s, int history, double* out) const {
  COPYCAT_CHECK_ARG(history >= 1 && period_s > 0, "joint state buffer: a window of ", history, " samples ",
                    period_s, " s apart; expected >= 1 and > 0");
  const size_t n = joints_.size();
  for (int k = 0; k < history; ++k) {
    if (!At(now_s - (history - 1 - k) * period_s, out + k * n)) return false;
  }
  return true;
}

double JointStateBuffer::latest_stamp() const {
  return samples_.empty() ? std::nan("") : samples_.back().stamp;
}

void JointStateBuffer::Clear() {
  std::fill(current_.begin(), current_.end(), std::nan(""));
  missing_ = joints_.size();
  latest_ = -1e300;
  samples_.clear();
}

}  // namespace copycat::control
