// Demonstration bags: recording is deterministic, bags round-trip exactly, and bad bags give
// clear errors without losing finished episodes. No roscore needed.
#include "copycat_ros/demo_bag.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <rosbag/view.h>
#include <std_msgs/String.h>
#include <topic_tools/shape_shifter.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

#include "copycat/common/check.h"
#include "copycat_ros/conversions.h"

namespace copycat_ros {
namespace {

using copycat::data::DemoSet;

// A scripted full-state policy: a fixed linear map, enough to make episodes.
class LinearPolicy : public copycat::data::FullStatePolicy {
 public:
  void Act(const double* obs, double* a) override {
    for (int i = 0; i < 3; ++i) a[i] = 0.3 * std::sin(obs[i + 1] * 5.0 + i);
  }
};

DemoSet SmallSet(uint64_t seed) {
  copycat::sim::EnvOptions env;
  env.robot = "hopper";
  env.max_episode_steps = 150;
  LinearPolicy p;
  DemoSet s = copycat::data::Record(env, p, 400, seed);
  s.expert_checksum = "0123456789abcdef";
  return s;
}

std::string Temp(const std::string& name) { return ::testing::TempDir() + "/" + name; }

TEST(Record, WholeEpisodesAndSeeded) {
  const DemoSet a = SmallSet(1), b = SmallSet(1), c = SmallSet(2);
  EXPECT_GE(a.transitions(), 400);
  for (const auto& e : a.episodes) {
    EXPECT_TRUE(e.terminated || e.length() == 150);
    EXPECT_EQ(e.positions.rows(), 5);
    EXPECT_EQ(e.full.rows(), 11);
    // The positions observation is the head of the full one for Hopper.
    EXPECT_EQ(e.positions, e.full.topRows(5));
  }
  ASSERT_EQ(a.episodes.size(), b.episodes.size());
  for (size_t i = 0; i < a.episodes.size(); ++i) EXPECT_EQ(a.episodes[i].actions, b.episodes[i].actions);
  EXPECT_NE(a.episodes[0].positions, c.episodes[0].positions);
}

TEST(DemoBag, RoundTripIsExact) {
  const DemoSet set = SmallSet(3);
  const std::string path = Temp("roundtrip.bag");
  WriteDemoBag(path, set);
  BagReadReport report;
  const DemoSet back = ReadDemoBag(path, &report);
  EXPECT_EQ(report.dropped_unfinished_episodes, 0);
  EXPECT_EQ(report.messages, 2 + 4 * set.transitions());  // metadata at open and at close
  EXPECT_EQ(back.env.robot, "hopper");
  EXPECT_EQ(back.env.max_episode_steps, 150);
  EXPECT_EQ(back.seed, 3u);
  EXPECT_EQ(back.expert_checksum, "0123456789abcdef");
  ASSERT_EQ(back.episodes.size(), set.episodes.size());
  for (size_t i = 0; i < set.episodes.size(); ++i) {
    EXPECT_EQ(back.episodes[i].positions, set.episodes[i].positions);
    EXPECT_EQ(back.episodes[i].full, set.episodes[i].full);
    EXPECT_EQ(back.episodes[i].actions, set.episodes[i].actions);
    EXPECT_EQ(back.episodes[i].rewards, set.episodes[i].rewards);
    EXPECT_EQ(back.episodes[i].terminated, set.episodes[i].terminated);
  }
  std::remove(path.c_str());
}

std::string ErrorOf(const std::string& path) {
  try {
    ReadDemoBag(path);
  } catch (const copycat::InvalidArgument& e) {
    return e.what();
  }
  return "";
}

TEST(DemoBag, BadBagsGiveClearErrors) {
  const std::string junk = Temp("junk.bag");
  std::ofstream(junk) << "this is not a bag";
  EXPECT_NE(ErrorOf(junk).find("cannot be read as a rosbag"), std::string::npos) << ErrorOf(junk);
  EXPECT_NE(ErrorOf(Temp("missing.bag")).find("missing.bag"), std::string::npos);

  // A bag cut short (as if the disk filled): a clear error naming the bag.
  const std::string path = Temp("full.bag"), cut = Temp("cut.bag");
  WriteDemoBag(path, SmallSet(4));
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() * 2 / 3);
  const std::string e = ErrorOf(cut);
  EXPECT_NE(e.find("cut.bag"), std::string::npos) << e;
  for (const auto& p : {junk, path, cut}) std::remove(p.c_str());
}

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(DemoBag, AFullDiskLeavesThePreviousBagUntouchedWithOneLineError) {
  const std::string path = ::testing::TempDir() + "/full_disk.bag";
  WriteDemoBag(path, SmallSet(5));
  const std::string before = FileBytes(path);
  ASSERT_GT(before.size(), 10000u);
  // A child under a file-size limit far below the new bag's size (as a full disk would be).
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    rlimit lim{};
    lim.rlim_cur = lim.rlim_max = 8192;
    setrlimit(RLIMIT_FSIZE, &lim);
    try {
      WriteDemoBag(path, SmallSet(6));
    } catch (const copycat::InvalidArgument& e) {
      const std::string m = e.what();
      _exit(m.find("write failed") != std::string::npos && m.find('\n') == std::string::npos ? 3 : 4);
    } catch (...) {
      _exit(5);
    }
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "the writer died of a signal";
  EXPECT_EQ(WEXITSTATUS(status), 3) << "0: no error; 4: an unclear message; 5: another exception";
  EXPECT_EQ(FileBytes(path), before);                     // byte-identical
  EXPECT_FALSE(std::ifstream(path + ".partial").good());  // and no fragment left
  std::remove(path.c_str());
}

TEST(DemoBag, AKilledWritersBagReadsBackAfterReindexWithItsFinishedEpisodes) {
  const std::string path = ::testing::TempDir() + "/killed.bag";
  for (const char* suffix : {"", ".partial", ".orig.partial"}) std::remove((path + suffix).c_str());
  const DemoSet set = SmallSet(7);
  ASSERT_GE(set.episodes.size(), 3u);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const copycat::sim::Env probe(set.env);
    DemoBagWriter w(path, probe.timing().dt_s, copycat::data::Metadata(set));
    w.WriteEpisode(0, set.episodes[0]);
    w.WriteEpisode(1, set.episodes[1]);
    // The third episode is cut off before its last step; it is long enough that the chunks
    // holding episode 1 have reached the disk.
    for (int t = 0; t + 1 < set.episodes[2].length(); ++t) {
      w.WriteStep(2, t, set.episodes[2].positions.col(t), set.episodes[2].full.col(t),
                  set.episodes[2].actions.col(t), set.episodes[2].rewards[t], false, false);
    }
    raise(SIGKILL);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_FALSE(std::ifstream(path).good());  // never renamed into place
  const std::string partial = path + ".partial";
  ASSERT_EQ(std::system(("rosbag reindex '" + partial + "' >/dev/null 2>&1").c_str()), 0);
  BagReadReport report;
  const DemoSet back = ReadDemoBag(partial, &report);
  ASSERT_EQ(back.episodes.size(), 2u);
  EXPECT_EQ(report.dropped_unfinished_episodes, 1);
  EXPECT_EQ(back.episodes[1].actions, set.episodes[1].actions);
  EXPECT_EQ(back.env.robot, "hopper");
  std::remove(partial.c_str());
  std::remove((path + ".orig.partial").c_str());
}

TEST(DemoBag, LengthFieldsBeyondTheFileAreRefusedBeforeRosbagAllocates) {
  // Found by scripts/fuzz.sh: a record length inside a chunk made rosbag ask for 2.3 GB.
  const std::string crafted =
      std::string(COPYCAT_SOURCE_DIR) + "/test/fuzz/corpus/bag/oom_rosbag_header_length.bag";
  try {
    ReadDemoBag(crafted);
    FAIL() << "the crafted bag was read";
  } catch (const copycat::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("not a valid bag"), std::string::npos) << e.what();
  }
  // A top-level record whose header claims more than the file holds.
  const DemoSet set = SmallSet(8);
  const std::string path = ::testing::TempDir() + "/long_header.bag";
  WriteDemoBag(path, set);
  std::string bytes = FileBytes(path);
  const uint32_t huge = 0x7fffffff;
  std::memcpy(&bytes[13 + 4096 + 8 + 100], &huge, 4);  // somewhere past the bag header record
  std::ofstream(path, std::ios::binary) << bytes;
  EXPECT_THROW(ReadDemoBag(path), copycat::InvalidArgument);
  std::remove(path.c_str());
}

TEST(DemoBag, NonFiniteValuesAreRefusedNamingTopicEpisodeAndStep) {
  DemoSet set = SmallSet(4);
  set.episodes[0].actions(1, 7) = std::nan("");
  const std::string path = ::testing::TempDir() + "/nan_action.bag";
  WriteDemoBag(path, set);
  try {
    ReadDemoBag(path);
    FAIL() << "a NaN action was read";
  } catch (const copycat::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("action of episode 0 step 7 holds a non-finite value"),
              std::string::npos)
        << e.what();
  }
  set = SmallSet(4);
  set.episodes[0].positions(0, 3) = std::numeric_limits<double>::infinity();
  WriteDemoBag(path, set);
  try {
    ReadDemoBag(path);
    FAIL() << "an inf observation was read";
  } catch (const copycat::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("observation of episode 0 step 3"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

TEST(DemoBag, AnUnfinishedLastEpisodeIsDroppedAndTheRestKept) {
  const DemoSet set = SmallSet(5);
  const std::string path = Temp("unfinished.bag");
  {
    DemoBagWriter w(path, 0.002, copycat::data::Metadata(set));
    w.WriteEpisode(0, set.episodes[0]);
    // Episode 1 stops half-way (the recorder was stopped).
    const auto& half = set.episodes[1];
    for (int t = 0; t < half.length() / 2; ++t) {
      w.WriteStep(1, t, half.positions.col(t), half.full.col(t), half.actions.col(t), half.rewards[t], false,
                  false);
    }
    w.Close(copycat::data::Metadata(set));
  }
  BagReadReport report;
  const DemoSet back = ReadDemoBag(path, &report);
  EXPECT_EQ(report.dropped_unfinished_episodes, 1);
  ASSERT_EQ(back.episodes.size(), 1u);
  EXPECT_EQ(back.episodes[0].actions, set.episodes[0].actions);
  std::remove(path.c_str());
}

// A plain `rosbag record` of namespaced topics: no metadata, an episode joined late, one left
// early; import keeps the complete ones exactly, and drops one with a lost message inside it.
void WriteRaw(rosbag::Bag& bag, uint32_t episode, const copycat::data::Episode& ep, int from, int to,
              int skip = -1) {
  for (int t = from; t < to; ++t) {
    if (t == skip) continue;
    const ros::Time stamp(1.0 + 0.002 * (episode * 1000 + t));
    auto v = [](const Eigen::VectorXd& x) { return std::vector<double>(x.data(), x.data() + x.size()); };
    bag.write("/sim/observation", stamp, ObservationMsg(episode, t, v(ep.positions.col(t)), stamp));
    bag.write("/sim/full_state", stamp, FullStateMsg(episode, t, v(ep.full.col(t)), stamp));
    bag.write("/sim/action", stamp, ActionMsg(episode, t, v(ep.actions.col(t)), stamp));
    const bool last = t + 1 == ep.length();
    bag.write(
        "/sim/step_info", stamp,
        StepInfoMsg(episode, t + 1, ep.rewards[t], last && ep.terminated, last && !ep.terminated, stamp));
  }
}

TEST(DemoBag, ARosbagRecordOfTheTopicsImportsItsCompleteEpisodes) {
  const DemoSet set = SmallSet(7);
  ASSERT_GE(set.episodes.size(), 3u);
  const std::string path = Temp("raw_record.bag");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    WriteRaw(bag, 4, set.episodes[0], 10, set.episodes[0].length());  // joined late
    WriteRaw(bag, 5, set.episodes[1], 0, set.episodes[1].length());
    WriteRaw(bag, 6, set.episodes[2], 0, set.episodes[2].length());
    WriteRaw(bag, 7, set.episodes[0], 0, 20);  // left early
  }
  EXPECT_THROW(ReadDemoBag(path), copycat::InvalidArgument);  // not a demonstration bag as it is
  BagReadReport report;
  const DemoSet back = ReadDemoBag(path, &report, &set.env);
  EXPECT_EQ(report.dropped_late_episodes, 1);
  EXPECT_EQ(report.dropped_unfinished_episodes, 1);
  ASSERT_EQ(back.episodes.size(), 2u);
  EXPECT_EQ(back.episodes[0].actions, set.episodes[1].actions);
  EXPECT_EQ(back.episodes[1].positions, set.episodes[2].positions);
  EXPECT_EQ(back.episodes[1].rewards, set.episodes[2].rewards);
  EXPECT_EQ(back.env.robot, "hopper");
  // Written as a demonstration bag, it reads back as one.
  WriteDemoBag(Temp("imported.bag"), back);
  EXPECT_EQ(ReadDemoBag(Temp("imported.bag")).episodes[1].actions, set.episodes[2].actions);

  // A lost step drops its episode, named with the step, and keeps the others; a lost message
  // of a step does the same. Every episode lost: refused with the counts (by import-bag).
  const std::string gap = Temp("raw_gap.bag");
  {
    rosbag::Bag bag(gap, rosbag::bagmode::Write);
    WriteRaw(bag, 0, set.episodes[1], 0, set.episodes[1].length(), /*skip=*/5);
    WriteRaw(bag, 1, set.episodes[2], 0, set.episodes[2].length());
  }
  BagReadReport gap_report;
  const DemoSet kept = ReadDemoBag(gap, &gap_report, &set.env);
  ASSERT_EQ(kept.episodes.size(), 1u);
  EXPECT_EQ(kept.episodes[0].actions, set.episodes[2].actions);
  EXPECT_EQ(gap_report.dropped_incomplete_episodes, 1);
  ASSERT_EQ(gap_report.dropped.size(), 1u);
  EXPECT_EQ(gap_report.dropped[0], "episode 0: step 5 is missing (" +
                                       std::to_string(set.episodes[1].length() - 1) + " steps, the last is step " +
                                       std::to_string(set.episodes[1].length() - 1) + ")");
  // The same gap in a demonstration bag (the package's own writer) is corruption: refused.
  const std::string demo_gap = Temp("demo_gap.bag");
  {
    rosbag::Bag bag(demo_gap, rosbag::bagmode::Write);
    std_msgs::String meta;
    meta.data = copycat::data::Metadata(set);
    bag.write(kMetadataTopic, ros::Time(1, 0), meta);
    WriteRaw(bag, 0, set.episodes[1], 0, set.episodes[1].length(), /*skip=*/5);
  }
  try {
    ReadDemoBag(demo_gap);
    ADD_FAILURE() << "a gap in a demonstration bag was accepted";
  } catch (const copycat::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("episode 0 has gaps: step 5 is missing"), std::string::npos)
        << e.what();
  }
  for (const auto& p : {path, gap, demo_gap, Temp("imported.bag")}) std::remove(p.c_str());
}

// The bag of a killed writer is `<out>.partial`: training on `<out>` names it and the recovery.
TEST(DemoBag, AMissingBagBesideItsPartialFileNamesTheRecovery) {
  const std::string path = Temp("killed.bag");
  std::remove(path.c_str());
  { std::ofstream(path + ".partial") << "#ROSBAG V2.0\n"; }
  const std::string e = ErrorOf(path);
  EXPECT_NE(e.find("'" + path + ".partial' beside it does"), std::string::npos) << e;
  EXPECT_NE(e.find("rosbag reindex " + path), std::string::npos) << e;
  std::remove((path + ".partial").c_str());
  const std::string none = ErrorOf(path);
  EXPECT_NE(none.find("cannot be opened (No such file or directory)"), std::string::npos) << none;
}

// The metadata message written at open says that its counts are provisional and where the
// final ones are; the one written at close is final, and the reader takes it.
TEST(DemoBag, TheFirstMetadataMessageSaysItsCountsAreProvisional) {
  const DemoSet set = SmallSet(2);
  const std::string path = Temp("meta.bag");
  WriteDemoBag(path, set);
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  std::vector<YAML::Node> metas;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(kMetadataTopic))) {
    metas.push_back(YAML::Load(m.instantiate<std_msgs::String>()->data));
  }
  ASSERT_EQ(metas.size(), 2u);
  EXPECT_FALSE(metas[0]["final"].as<bool>());
  EXPECT_EQ(metas[0]["transitions"].as<int64_t>(), 0);
  EXPECT_NE(metas[0]["totals"].as<std::string>().find("last /copycat/metadata message"), std::string::npos);
  EXPECT_TRUE(metas[1]["final"].as<bool>());
  EXPECT_EQ(metas[1]["transitions"].as<int64_t>(), set.transitions());
  std::remove(path.c_str());
}

TEST(DemoBag, AnotherMessageVersionIsNamedNotCalledMissing) {
  const DemoSet set = SmallSet(2);
  const std::string path = Temp("old_action.bag");
  WriteDemoBag(path, set);
  {
    // Append an `action` message of an older definition (another md5) to the same bag.
    rosbag::Bag bag(path, rosbag::bagmode::Append);
    topic_tools::ShapeShifter old;
    old.morph("0123456789abcdef0123456789abcdef", "copycat_imitation/Action", "uint32 episode\n", "");
    std::vector<uint8_t> bytes(4, 0);
    ros::serialization::IStream in(bytes.data(), static_cast<uint32_t>(bytes.size()));
    old.read(in);
    bag.write("action", ros::Time(2, 0), old);
  }
  const std::string e = ErrorOf(path);
  EXPECT_NE(e.find("copycat_imitation/Action with definition md5 0123456789abcdef"), std::string::npos) << e;
  EXPECT_NE(e.find("re-record"), std::string::npos) << e;
  std::remove(path.c_str());
}

}  // namespace
}  // namespace copycat_ros
