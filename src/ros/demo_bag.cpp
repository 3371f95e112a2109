#include "copycat_ros/demo_bag.h"

#include <ros/exception.h>
#include <sys/stat.h>
#include <rosbag/view.h>
#include <std_msgs/String.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <set>

#include "copycat/common/check.h"
#include "copycat/common/options.h"
#include "copycat/common/yaml_text.h"
#include "copycat/data/step_assembly.h"
#include "copycat_imitation/Action.h"
#include "copycat_imitation/FullState.h"
#include "copycat_imitation/Observation.h"
#include "copycat_imitation/StepInfo.h"
#include "copycat_ros/conversions.h"
#include "copycat_ros/message_bounds.h"
#include "copycat_ros/topics.h"

namespace copycat_ros {

using copycat::InvalidArgument;
using copycat::StrCat;

namespace {

std::vector<double> ToVector(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

// The metadata message at open carries the counts known then (none): it says so in its own
// fields, and where the totals are, for whoever reads it first (`rostopic echo -n 1`).
std::string MarkMetadata(const std::string& yaml, bool final) {
  YAML::Node meta = YAML::Load(yaml);
  meta["final"] = final;
  if (!final) {
    meta["totals"] =
        "provisional: transitions and episodes are the counts at open; the final counts are in the last "
        "/copycat/metadata message, written when the recording closes";
  }
  return copycat::EmitYaml(meta);
}

}  // namespace

DemoBagWriter::DemoBagWriter(const std::string& path, double dt_s, const std::string& metadata_yaml)
    : bag_(std::make_unique<rosbag::Bag>()), path_(path), partial_(path + ".partial"), dt_s_(dt_s) {
  try {
    bag_->open(partial_, rosbag::bagmode::Write);
    bag_->setChunkThreshold(64 * 1024);
  } catch (const rosbag::BagException& e) {
    throw InvalidArgument(StrCat("bag '", path, "': cannot be written (", partial_, "): ", e.what()));
  }
  open_ = true;
  std_msgs::String meta;
  meta.data = MarkMetadata(metadata_yaml, /*final=*/false);
  try {
    bag_->write(kMetadataTopic, ros::Time(1, 0), meta);
  } catch (const rosbag::BagException& e) {
    Fail("writing its metadata", e);
  }
}

DemoBagWriter::~DemoBagWriter() {
  if (!open_) return;
  try {
    bag_->close();
  } catch (const std::exception&) {
    (void)bag_.release();  // see the member's comment
  }
}

void DemoBagWriter::Fail(const std::string& what, const std::exception& e) {
  const int err = errno;
  try {
    bag_->close();
  } catch (const std::exception&) {
    (void)bag_.release();  // see the member's comment
  }
  open_ = false;
  std::remove(partial_.c_str());
  throw InvalidArgument(StrCat("bag '", path_, "': write failed while ", what, " (", e.what(),
                               err != 0 ? StrCat("; ", std::strerror(err)) : std::string(),
                               "); the previous file at that path, if any, is untouched"));
}

void DemoBagWriter::Close(const std::string& metadata_yaml) {
  if (!open_) return;
  std_msgs::String meta;
  meta.data = MarkMetadata(metadata_yaml, /*final=*/true);
  try {
    bag_->write(kMetadataTopic, ros::Time(1, 0), meta);
    bag_->close();
  } catch (const rosbag::BagException& e) {
    Fail("closing it", e);
  }
  open_ = false;
  if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    std::remove(partial_.c_str());
    throw InvalidArgument(
        StrCat("bag '", path_, "': cannot move the finished bag into place: ", std::strerror(err)));
  }
}

void DemoBagWriter::WriteEpisode(uint32_t episode, const copycat::data::Episode& ep) {
  for (int t = 0; t < ep.length(); ++t) {
    const bool last = t + 1 == ep.length();
    WriteStep(episode, static_cast<uint32_t>(t), ep.positions.col(t), ep.full.col(t), ep.actions.col(t),
              ep.rewards[t], last && ep.terminated, last && !ep.terminated);
  }
}

void DemoBagWriter::WriteStep(uint32_t episode, uint32_t step, const Eigen::VectorXd& positions,
                              const Eigen::VectorXd& full, const Eigen::VectorXd& action, double reward,
                              bool terminated, bool truncated) {
  // A run-wide clock: 1 s + ticks x dt, so bag order is step order across episodes.
  const ros::Time stamp(1.0 + static_cast<double>(ticks_) * dt_s_ + 1e-9);
  const ros::Time after(1.0 + static_cast<double>(ticks_ + 1) * dt_s_);
  ++ticks_;
  const auto obs = ObservationMsg(episode, step, ToVector(positions), stamp);
  const auto fs = FullStateMsg(episode, step, ToVector(full), stamp);
  const auto act = ActionMsg(episode, step, ToVector(action), stamp);
  const auto info = StepInfoMsg(episode, step + 1, reward, terminated, truncated, after);
  try {
    bag_->write(topics::kObservation, stamp, obs);
    bag_->write(topics::kFullState, stamp, fs);
    bag_->write(topics::kAction, stamp, act);
    bag_->write(topics::kStepInfo, after, info);
  } catch (const rosbag::BagException& e) {
    Fail(StrCat("writing episode ", episode, " step ", step), e);
  }
}

void WriteDemoBag(const std::string& path, const copycat::data::DemoSet& set) {
  const copycat::sim::Env probe(set.env);
  // At open, what a recorder knows then (no episodes yet), as the demo_recorder node writes it.
  copycat::data::DemoSet header;
  header.env = set.env;
  header.seed = set.seed;
  header.expert_checksum = set.expert_checksum;
  header.expert_path = set.expert_path;
  DemoBagWriter writer(path, probe.timing().dt_s, copycat::data::Metadata(header));
  for (size_t e = 0; e < set.episodes.size(); ++e)
    writer.WriteEpisode(static_cast<uint32_t>(e), set.episodes[e]);
  writer.Close(copycat::data::Metadata(set));
}

namespace {

template <typename M>
void CheckDefinition(const std::string& path, const rosbag::ConnectionInfo& c) {
  if (c.datatype != ros::message_traits::DataType<M>::value()) return;
  COPYCAT_CHECK_ARG(c.md5sum == ros::message_traits::MD5Sum<M>::value(), "bag '", path, "': topic '", c.topic,
                    "' holds ", c.datatype, " with definition md5 ", c.md5sum, "; this build reads md5 ",
                    ros::message_traits::MD5Sum<M>::value(),
                    " (recorded by another version of copycat_imitation: re-record it)");
}

}  // namespace

// rosbag trusts the length fields of a bag's records and allocates what they claim (a crafted
// 1 KB bag asked for 2.3 GB; scripts/fuzz.sh found it). Before rosbag opens a bag, every
// record's header and data length is checked against the bytes that remain, in the file and,
// for an uncompressed chunk, in the chunk; a compressed chunk's claimed size is bounded.
// An unindexed bag (index_pos 0: a killed writer) is left to rosbag, which names it so.
namespace {

uint32_t ReadU32(const char* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

// The header's fields (name=value, each behind a 4-byte length) into `fields`.
bool ParseHeader(const std::string& h, std::map<std::string, std::string>* fields) {
  size_t i = 0;
  while (i < h.size()) {
    if (h.size() - i < 4) return false;
    const uint32_t n = ReadU32(h.data() + i);
    i += 4;
    if (n > h.size() - i) return false;
    const std::string f = h.substr(i, n);
    i += n;
    const size_t eq = f.find('=');
    if (eq == std::string::npos) return false;
    (*fields)[f.substr(0, eq)] = f.substr(eq + 1);
  }
  return true;
}

// Walks the records of a chunk held in memory: each one's lengths and header fields must fit;
// their start offsets go into `starts` (what the chunk's index records may point at).
void CheckInnerRecords(const std::string& path, const std::string& data, uint64_t chunk_at,
                       std::set<uint32_t>* starts) {
  size_t i = 0;
  while (i < data.size()) {
    auto fail = [&](const char* what) {
      throw InvalidArgument(StrCat("bag '", path, "': the chunk at offset ", chunk_at, " holds a record at ",
                                   i, " whose ", what, "; not a valid bag"));
    };
    starts->insert(static_cast<uint32_t>(i));
    if (data.size() - i < 4) fail("header length runs past the chunk");
    const uint32_t h = ReadU32(data.data() + i);
    if (h > data.size() - i - 4) fail("header bytes run past the chunk");
    std::map<std::string, std::string> fields;
    if (!ParseHeader(data.substr(i + 4, h), &fields)) fail("header fields are malformed");
    i += 4 + h;
    if (data.size() - i < 4) fail("data length runs past the chunk");
    const uint32_t d = ReadU32(data.data() + i);
    if (d > data.size() - i - 4) fail("data bytes run past the chunk");
    i += 4 + d;
  }
}

template <typename T>
bool Field(const std::map<std::string, std::string>& fields, const char* name, T* out) {
  const auto it = fields.find(name);
  if (it == fields.end() || it->second.size() != sizeof(T)) return false;
  std::memcpy(out, it->second.data(), sizeof(T));
  return true;
}

void CheckBagFraming(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in.good()) return;  // rosbag names the problem
  in.seekg(0, std::ios::end);
  const uint64_t size = static_cast<uint64_t>(in.tellg());
  const std::string magic = "#ROSBAG V2.0\n";
  std::string head(magic.size(), '\0');
  in.seekg(0);
  if (!in.read(head.data(), static_cast<std::streamsize>(head.size())) || head != magic)
    return;  // rosbag's error
  uint64_t pos = magic.size(), index_pos = 0;
  constexpr uint32_t kMaxHeader = 16u << 20;
  std::set<uint64_t> records, chunks, chunk_refs;
  std::set<uint32_t> inner;  // record starts in the last uncompressed chunk
  bool first = true, last_chunk_checked = false;
  while (pos < size) {
    auto fail = [&](const std::string& what) {
      throw InvalidArgument(StrCat("bag '", path, "': the record at offset ", pos, " ", what, " (file size ",
                                   size, "); not a valid bag"));
    };
    records.insert(pos);
    char len[4];
    if (size - pos < 4 || !in.seekg(static_cast<std::streamoff>(pos)) || !in.read(len, 4)) fail("is cut off");
    const uint32_t h = ReadU32(len);
    if (h > kMaxHeader || h > size - pos - 4) fail(StrCat("claims a ", h, "-byte header"));
    std::string header(h, '\0');
    in.read(header.data(), h);
    std::map<std::string, std::string> fields;
    if (!ParseHeader(header, &fields)) fail("has a malformed header");
    if (size - pos - 4 - h < 4 || !in.read(len, 4)) fail("is cut off before its data length");
    const uint32_t d = ReadU32(len);
    if (d > size - pos - 8 - h) fail(StrCat("claims ", d, " data bytes"));
    uint8_t op = 0;
    if (!Field(fields, "op", &op)) fail("has no op field");
    if (first) {
      first = false;
      if (op != 0x03 || !Field(fields, "index_pos", &index_pos)) fail("is not a bag header");
      if (index_pos == 0) return;  // unindexed: rosbag says so and how to fix it
    } else if (op == 0x05) {       // a chunk
      std::string compression;
      compression = fields.count("compression") ? fields["compression"] : "";
      uint32_t unpacked = 0;
      if (!Field(fields, "size", &unpacked)) fail("is a chunk without its size");
      chunks.insert(pos);
      inner.clear();
      last_chunk_checked = compression == "none";
      if (compression == "none") {
        if (unpacked != d) fail(StrCat("is an uncompressed chunk of ", d, " bytes claiming ", unpacked));
        std::string data(d, '\0');
        in.read(data.data(), d);
        CheckInnerRecords(path, data, pos, &inner);
      } else if (unpacked > (1u << 30)) {
        fail(StrCat("is a compressed chunk claiming ", unpacked, " bytes"));
      }
    } else if (op == 0x04 && last_chunk_checked) {  // the index of the chunk before it
      uint32_t count = 0, ver = 0;
      if (!Field(fields, "count", &count) || !Field(fields, "ver", &ver) || ver != 1 ||
          static_cast<uint64_t>(count) * 12 != d) {
        fail("is an index record whose count does not match its data");
      }
      std::string data(d, '\0');
      in.read(data.data(), d);
      for (uint32_t k = 0; k < count; ++k) {
        const uint32_t offset = ReadU32(data.data() + 12 * k + 8);
        if (!inner.count(offset)) fail(StrCat("indexes offset ", offset, ", where its chunk has no record"));
      }
    } else if (op == 0x06) {  // chunk info: must point at a chunk
      uint64_t chunk_pos = 0;
      if (!Field(fields, "chunk_pos", &chunk_pos)) fail("is a chunk info without chunk_pos");
      chunk_refs.insert(chunk_pos);
    }
    pos += 8 + static_cast<uint64_t>(h) + d;
  }
  auto fail_at_end = [&](const std::string& what) {
    throw InvalidArgument(StrCat("bag '", path, "': ", what, "; not a valid bag"));
  };
  if (!records.count(index_pos))
    fail_at_end(StrCat("the header's index_pos ", index_pos, " is not a record"));
  for (uint64_t c : chunk_refs) {
    if (!chunks.count(c)) fail_at_end(StrCat("a chunk info points at offset ", c, ", which is not a chunk"));
  }
}

// The step messages are laid out as Header then episode, step, then for Observation/FullState/
// Action a float64[] (and Action's string source); their lengths are checked against the
// message's own size before it is deserialized (copycat_ros/message_bounds.h). (A layout change
// to msg/*.msg must follow here; the round-trip tests would catch a mismatch.)
void CheckStepMessage(const std::string& path, const rosbag::MessageInstance& m, bool has_array,
                      bool has_string) {
  MessageBounds b(path, m);
  b.Header();
  b.Bytes(8, "episode/step");
  if (has_array) b.Float64s("array");
  if (has_string) b.String("source");
}

}  // namespace

void OpenBagForReading(const std::string& path, rosbag::Bag* bag) {
  {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
      const int err = errno;
      const std::string partial = path + ".partial";
      COPYCAT_CHECK_ARG(::stat(partial.c_str(), &st) != 0, "bag '", path, "' does not exist, but '", partial,
                        "' beside it does: the recording of a writer that was stopped before it closed the bag. "
                        "Recover what it wrote with `mv ",
                        partial, " ", path, " && rosbag reindex ", path, "`");
      throw InvalidArgument(StrCat("bag '", path, "': cannot be opened (", std::strerror(err), ")"));
    }
    COPYCAT_CHECK_ARG(!S_ISDIR(st.st_mode), "bag '", path, "' is a directory; expected a bag file");
  }
  CheckBagFraming(path);
  try {
    bag->open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagUnindexedException&) {
    throw InvalidArgument(
        StrCat("bag '", path, "': unindexed (the writer was killed before closing it); run `rosbag reindex ",
               path, "` first"));
  } catch (const rosbag::BagException& e) {
    throw InvalidArgument(StrCat("bag '", path, "': cannot be read as a rosbag: ", e.what()));
  }
}

copycat::data::DemoSet ReadDemoBag(const std::string& path, BagReadReport* report,
                                   const copycat::sim::EnvOptions* raw_env) {
  rosbag::Bag bag;
  OpenBagForReading(path, &bag);
  copycat::data::DemoSet set;
  copycat::data::StepAssembler steps;
  BagReadReport local;
  BagReadReport& r = report != nullptr ? *report : local;
  bool have_meta = false;
  try {
    rosbag::View view(bag);
    // A message definition of another version cannot be read: say so, not "missing".
    for (const rosbag::ConnectionInfo* c : view.getConnections()) {
      CheckDefinition<copycat_imitation::Observation>(path, *c);
      CheckDefinition<copycat_imitation::FullState>(path, *c);
      CheckDefinition<copycat_imitation::Action>(path, *c);
      CheckDefinition<copycat_imitation::StepInfo>(path, *c);
    }
    for (const rosbag::MessageInstance& m : view) {
      ++r.messages;
      using ros::message_traits::DataType;
      const std::string& type = m.getDataType();
      if (type == DataType<copycat_imitation::Observation>::value() ||
          type == DataType<copycat_imitation::FullState>::value()) {
        CheckStepMessage(path, m, /*has_array=*/true, /*has_string=*/false);
      } else if (type == DataType<copycat_imitation::Action>::value()) {
        CheckStepMessage(path, m, true, true);
      } else if (type == DataType<copycat_imitation::StepInfo>::value()) {
        CheckStepMessage(path, m, false, false);
      }
      const std::string& topic = m.getTopic();
      if (topic == kMetadataTopic && raw_env == nullptr) {
        auto s = m.instantiate<std_msgs::String>();
        if (!s) continue;
        const YAML::Node meta = YAML::Load(s->data);
        set.env = copycat::LoadOptions<copycat::sim::EnvOptions>(meta["env"],
                                                                 StrCat("bag '", path, "' metadata: env"));
        set.seed = meta["seed"].as<uint64_t>(0);
        set.expert_checksum = meta["expert_checksum"].as<std::string>("");
        set.expert_path = meta["expert_path"].as<std::string>("");
        set.rewards_known = meta["rewards_known"].as<bool>(true);
        set.provenance = meta["provenance"] ? copycat::EmitYaml(meta["provenance"]) : std::string();
        have_meta = true;
      } else if (auto o = m.instantiate<copycat_imitation::Observation>()) {
        steps.Observation(o->episode, o->step, o->positions);
      } else if (auto f = m.instantiate<copycat_imitation::FullState>()) {
        steps.FullState(f->episode, f->step, f->observation);
      } else if (auto a = m.instantiate<copycat_imitation::Action>()) {
        steps.Action(a->episode, a->step, a->action);
      } else if (auto i = m.instantiate<copycat_imitation::StepInfo>()) {
        COPYCAT_CHECK_ARG(i->step >= 1, "bag '", path, "': step_info of episode ", i->episode,
                          " has step 0; expected >= 1");
        steps.Outcome(i->episode, i->step - 1, i->reward, i->terminated, i->truncated);
      }
    }
  } catch (const rosbag::BagException& e) {
    throw InvalidArgument(
        StrCat("bag '", path, "': read failed after ", r.messages, " messages: ", e.what()));
  } catch (const ros::Exception& e) {  // e.g. a message whose bytes overrun its own length
    throw InvalidArgument(
        StrCat("bag '", path, "': message ", r.messages, " cannot be deserialized: ", e.what()));
  } catch (const YAML::Exception& e) {
    throw InvalidArgument(StrCat("bag '", path, "': metadata is not valid YAML: ", e.what()));
  }
  if (raw_env != nullptr) {
    set.env = *raw_env;
    have_meta = true;
  }
  COPYCAT_CHECK_ARG(have_meta, "bag '", path, "': no ", kMetadataTopic,
                    " message; not a copycat demonstration bag (a plain `rosbag record` of the topics: "
                    "copycat import-bag)");
  set.episodes = steps.Finish(set.env, raw_env != nullptr, StrCat("bag '", path, "'"), &r);
  return set;
}

}  // namespace copycat_ros
