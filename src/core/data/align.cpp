#include "copycat/data/align.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "copycat/common/check.h"
#include "copycat/common/yaml_text.h"

namespace copycat::data {

void StampedStream::Add(double stamp_s, double receive_s, const double* values) {
  stamp_.push_back(stamp_s);
  receive_.push_back(receive_s);
  values_.insert(values_.end(), values, values + dim_);
  why_.emplace_back();
}

void StampedStream::AddBad(double stamp_s, double receive_s, std::string why) {
  stamp_.push_back(stamp_s);
  receive_.push_back(receive_s);
  values_.insert(values_.end(), static_cast<size_t>(dim_), std::numeric_limits<double>::quiet_NaN());
  why_.push_back(why.empty() ? std::string("unusable") : std::move(why));
}

void AlignOptions::Validate() const {
  COPYCAT_CHECK_ARG(std::isfinite(period_s) && period_s > 0, "align: the control period is ", period_s,
                    " s; expected > 0");
  COPYCAT_CHECK_ARG(std::isfinite(max_gap_s) && max_gap_s >= period_s, "align: max_gap_s is ", max_gap_s,
                    "; expected at least the control period (", period_s, " s)");
  COPYCAT_CHECK_ARG(std::isfinite(max_jitter_s) && max_jitter_s >= 0, "align: max_jitter_s is ", max_jitter_s,
                    "; expected >= 0");
  COPYCAT_CHECK_ARG(min_ticks >= 1, "align: min_ticks is ", min_ticks, "; expected >= 1");
}

namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  return v[mid];
}

// The receive times at which a stream's stamps go back by more than the jitter allowed.
void FindRestarts(const StampedStream& s, double max_jitter_s, std::vector<double>* cuts, AlignReport* r) {
  double hi = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < s.size(); ++i) {
    const double t = s.stamp(i);
    if (t < hi - max_jitter_s) {
      cuts->push_back(s.receive(i));
      hi = t;
      continue;
    }
    if (t < hi) ++r->reordered;
    hi = std::max(hi, t);
  }
}

// A run: indices into a stream, by stamp, of good samples with no gap over max_gap_s.
using Run = std::vector<size_t>;

std::vector<Run> Runs(const StampedStream& s, const std::vector<size_t>& epoch,
                      const std::vector<double>& markers, const AlignOptions& o, AlignReport* r) {
  std::vector<size_t> order = epoch;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return s.stamp(a) < s.stamp(b); });
  std::vector<Run> runs;
  Run current;
  auto close = [&] {
    if (!current.empty()) runs.push_back(std::move(current));
    current.clear();
  };
  for (size_t i : order) {
    if (!s.good(i)) {
      close();
      continue;  // reported once, in arrival order, by Align
    }
    if (!current.empty()) {
      const double prev = s.stamp(current.back()), t = s.stamp(i);
      const auto m = std::upper_bound(markers.begin(), markers.end(), prev);
      if (t - prev > o.max_gap_s) {
        ++r->gaps;
        r->gap_records.push_back({s.topic(), prev, t});
        close();
      } else if (m != markers.end() && *m <= t) {
        close();
      }
    }
    current.push_back(i);
  }
  close();
  return runs;
}

void Emit(const StampedStream& state, const StampedStream& command, const Run& sr, const Run& cr, double a,
          double b, const AlignOptions& o, std::vector<AlignedEpisode>* out, AlignReport* r) {
  const double first = a + o.period_s / 4;
  const int64_t ticks = std::max<int64_t>(
      0, static_cast<int64_t>(std::floor((b - first + kStampTolerance_s) / o.period_s)) + 1);
  if (ticks < o.min_ticks) {
    ++r->short_episodes;
    r->short_ticks += ticks;
    return;
  }
  AlignedEpisode ep;
  ep.state.resize(state.dim(), ticks);
  ep.command.resize(command.dim(), ticks);
  EpisodeReport rep;
  rep.start_s = first;
  rep.ticks = ticks;
  rep.duration_s = static_cast<double>(ticks - 1) * o.period_s;
  size_t si = 0, ci = 0;  // positions in sr, cr: the latest sample at or before the tick
  size_t s_first = 0, c_first = 0;
  for (int64_t k = 0; k < ticks; ++k) {
    const double t = first + static_cast<double>(k) * o.period_s;
    const size_t s_before = si, c_before = ci;
    while (si + 1 < sr.size() && state.stamp(sr[si + 1]) <= t + kStampTolerance_s) ++si;
    while (ci + 1 < cr.size() && command.stamp(cr[ci + 1]) <= t + kStampTolerance_s) ++ci;
    if (k == 0) {
      s_first = si;
      c_first = ci;
    } else {
      rep.state_holds += si == s_before;
      rep.command_holds += ci == c_before;
    }
    const double* v = state.values(sr[si]);
    Eigen::Map<const Eigen::VectorXd> held(v, state.dim());
    const double ts = state.stamp(sr[si]);
    if (o.mode == AlignMode::kLinear && ts < t - kStampTolerance_s && si + 1 < sr.size()) {
      const double t1 = state.stamp(sr[si + 1]);
      const double w = (t - ts) / (t1 - ts);
      Eigen::Map<const Eigen::VectorXd> next(state.values(sr[si + 1]), state.dim());
      ep.state.col(k) = held + w * (next - held);
    } else {
      ep.state.col(k) = held;
    }
    ep.command.col(k) = Eigen::Map<const Eigen::VectorXd>(command.values(cr[ci]), command.dim());
  }
  auto gap = [&](const StampedStream& s, const Run& run, size_t from, size_t to) {
    for (size_t j = from; j < to && j + 1 < run.size(); ++j) {
      const double g = s.stamp(run[j + 1]) - s.stamp(run[j]);
      if (g > rep.largest_gap_s) {
        rep.largest_gap_s = g;
        rep.largest_gap_topic = s.topic();
      }
    }
  };
  gap(state, sr, s_first, si + (o.mode == AlignMode::kLinear ? 1 : 0));
  gap(command, cr, c_first, ci);
  r->episodes.push_back(rep);
  out->push_back(std::move(ep));
}

}  // namespace

std::vector<AlignedEpisode> Align(const StampedStream& state, const StampedStream& command,
                                  std::vector<double> markers, const AlignOptions& o, AlignReport* report) {
  o.Validate();
  COPYCAT_CHECK_ARG(state.dim() >= 1 && command.dim() >= 1, "align: the state has ", state.dim(),
                    " values and the command ", command.dim(), "; expected >= 1 each");
  AlignReport local;
  AlignReport& r = report != nullptr ? *report : local;
  r = AlignReport();
  std::sort(markers.begin(), markers.end());
  r.markers = static_cast<int64_t>(markers.size());
  // Every bad sample, in arrival order of each stream.
  for (const StampedStream* s : {&state, &command}) {
    for (size_t i = 0; i < s->size(); ++i) {
      if (!s->good(i)) r.drops.push_back({s->topic(), s->stamp(i), s->why(i)});
    }
  }
  std::vector<double> cuts;
  FindRestarts(state, o.max_jitter_s, &cuts, &r);
  FindRestarts(command, o.max_jitter_s, &cuts, &r);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  r.restarts = static_cast<int64_t>(cuts.size());
  r.restart_times_s = cuts;
  const size_t epochs = cuts.size() + 1;
  auto epoch_of = [&](double receive) {
    return static_cast<size_t>(std::upper_bound(cuts.begin(), cuts.end(), receive) - cuts.begin());
  };
  std::vector<std::vector<size_t>> state_epochs(epochs), command_epochs(epochs);
  for (size_t i = 0; i < state.size(); ++i) state_epochs[epoch_of(state.receive(i))].push_back(i);
  for (size_t i = 0; i < command.size(); ++i) command_epochs[epoch_of(command.receive(i))].push_back(i);

  std::vector<AlignedEpisode> out;
  for (size_t e = 0; e < epochs; ++e) {
    const std::vector<Run> sr = Runs(state, state_epochs[e], markers, o, &r);
    const std::vector<Run> cr = Runs(command, command_epochs[e], markers, o, &r);
    // The overlaps of two sorted lists of disjoint intervals.
    size_t i = 0, j = 0;
    while (i < sr.size() && j < cr.size()) {
      const double s0 = state.stamp(sr[i].front()), s1 = state.stamp(sr[i].back());
      const double c0 = command.stamp(cr[j].front()), c1 = command.stamp(cr[j].back());
      const double a = std::max(s0, c0), b = std::min(s1, c1);
      if (a <= b + kStampTolerance_s) {
        // Only the samples at or after the start matter, and the latest before it.
        Run s_part, c_part;
        for (size_t k : sr[i]) {
          if (state.stamp(k) <= a + kStampTolerance_s && !s_part.empty()) s_part.clear();
          s_part.push_back(k);
        }
        for (size_t k : cr[j]) {
          if (command.stamp(k) <= a + kStampTolerance_s && !c_part.empty()) c_part.clear();
          c_part.push_back(k);
        }
        Emit(state, command, s_part, c_part, a, b, o, &out, &r);
      }
      if (s1 < c1) {
        ++i;
      } else {
        ++j;
      }
    }
  }

  // Delays, for the report (and for choosing --command-delay-s).
  std::vector<double> delays, reaction;
  std::vector<double> state_stamps;
  for (size_t i = 0; i < state.size(); ++i) {
    if (!state.good(i)) continue;
    delays.push_back(state.receive(i) - state.stamp(i));
    state_stamps.push_back(state.stamp(i));
  }
  std::sort(state_stamps.begin(), state_stamps.end());
  for (size_t i = 0; i < command.size(); ++i) {
    if (!command.good(i)) continue;
    const auto it = std::upper_bound(state_stamps.begin(), state_stamps.end(), command.stamp(i));
    if (it != state_stamps.begin()) reaction.push_back(command.stamp(i) - *(it - 1));
  }
  r.state_delay_s = Median(delays);
  r.command_after_state_s = Median(reaction);
  return out;
}

std::string AlignReport::Yaml(const AlignOptions& o) const {
  YAML::Node n;
  n["options"]["period_s"] = o.period_s;
  n["options"]["align"] = EnumToString(o.mode);
  n["options"]["max_gap_s"] = o.max_gap_s;
  n["options"]["max_jitter_s"] = o.max_jitter_s;
  n["options"]["min_ticks"] = o.min_ticks;
  n["episodes"] = YAML::Node(YAML::NodeType::Sequence);
  for (const EpisodeReport& e : episodes) {
    YAML::Node x;
    x["start_s"] = e.start_s;
    x["duration_s"] = e.duration_s;
    x["ticks"] = e.ticks;
    x["state_holds"] = e.state_holds;
    x["command_holds"] = e.command_holds;
    x["largest_gap_s"] = e.largest_gap_s;
    x["largest_gap_topic"] = e.largest_gap_topic;
    n["episodes"].push_back(x);
  }
  // Every drop and gap up to a bound, then how many more: a recording with a broken joint for an
  // hour must not make the metadata as large as the data.
  const auto bounded = [&](const char* key, const char* more, size_t count, const auto& item) {
    constexpr size_t kListed = 1000;
    n[key] = YAML::Node(YAML::NodeType::Sequence);
    for (size_t i = 0; i < count && i < kListed; ++i) n[key].push_back(item(i));
    if (count > kListed) n[more] = static_cast<int64_t>(count - kListed);
  };
  bounded("drops", "drops_not_listed", drops.size(), [&](size_t i) {
    YAML::Node x;
    x["topic"] = drops[i].topic;
    x["time_s"] = drops[i].time_s;
    x["why"] = drops[i].why;
    return x;
  });
  n["dropped_samples"] = static_cast<int64_t>(drops.size());
  bounded("gap_list", "gaps_not_listed", gap_records.size(), [&](size_t i) {
    YAML::Node x;
    x["topic"] = gap_records[i].topic;
    x["from_s"] = gap_records[i].from_s;
    x["to_s"] = gap_records[i].to_s;
    return x;
  });
  n["short_episodes"] = short_episodes;
  n["short_ticks"] = short_ticks;
  n["reordered"] = reordered;
  n["restarts"] = restarts;
  n["gaps"] = gaps;
  n["markers"] = markers;
  n["state_delay_s"] = state_delay_s;
  n["command_after_state_s"] = command_after_state_s;
  return EmitYaml(n);
}

}  // namespace copycat::data
