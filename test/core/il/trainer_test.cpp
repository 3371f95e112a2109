#include "copycat/il/trainer.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "copycat/data/windows.h"
#include "copycat/eval/evaluate.h"
#include "copycat/eval/predictability.h"
#include "copycat/nn/checkpoint.h"

namespace copycat::il {
namespace {

// A synthetic demonstration set: obs_t encodes (t, episode), a_t is a smooth function of them.
data::DemoSet Synthetic(int episodes, int length) {
  data::DemoSet s;
  s.env.robot = "hopper";
  for (int e = 0; e < episodes; ++e) {
    data::Episode ep;
    ep.positions.resize(5, length);
    ep.full.resize(11, length);
    ep.actions.resize(3, length);
    ep.rewards.setZero(length);
    for (int t = 0; t < length; ++t) {
      ep.positions.col(t) << 0.1 * t, e, std::sin(t), std::cos(0.7 * t), 0.05 * t * e;
      ep.full.col(t).setConstant(t);
      for (int i = 0; i < 3; ++i) ep.actions(i, t) = std::sin(0.3 * t + i + e);
    }
    s.episodes.push_back(ep);
  }
  return s;
}

TEST(Windows, NeverCrossEpisodeBoundaries) {
  const data::DemoSet s = Synthetic(3, 10);
  const data::Windows w = data::MakeWindows(s, {0, 1, 2}, 3);
  EXPECT_EQ(w.size(), 3 * (10 - 2));
  for (int k = 0; k < w.size(); ++k) {
    const auto& ep = s.episodes[w.episode[k]];
    const int t = w.step[k];
    ASSERT_GE(t, 2);
    for (int h = 0; h < 3; ++h) {
      EXPECT_EQ(w.obs.block(h * 5, k, 5, 1), ep.positions.col(t - 2 + h).cast<float>()) << k;
    }
    EXPECT_EQ(w.act.col(k), ep.actions.col(t).cast<float>());
    EXPECT_EQ(w.prev_act.col(k), ep.actions.col(t - 1).cast<float>());
  }
  // History 1 still needs a previous action: windows start at t = 1.
  EXPECT_EQ(data::MakeWindows(s, {0}, 1).size(), 9);
}

TEST(Split, NoTrajectoryIsInBothSplits) {
  for (int n : {2, 5, 11, 50}) {
    const data::Split sp = data::SplitByTrajectory(n, 0.2, 7);
    std::set<int> train(sp.train.begin(), sp.train.end());
    for (int e : sp.test) EXPECT_EQ(train.count(e), 0u);
    EXPECT_EQ(sp.train.size() + sp.test.size(), static_cast<size_t>(n));
    EXPECT_GE(sp.test.size(), 1u);
    EXPECT_GE(sp.train.size(), 1u);
  }
  EXPECT_EQ(data::SplitByTrajectory(10, 0.2, 1).test, data::SplitByTrajectory(10, 0.2, 1).test);
}

TEST(HistoryWindow, EdgePadsAtTheStartAndShifts) {
  HistoryWindow w(3, 2);
  const double a[2] = {1, 2}, b[2] = {3, 4};
  w.Reset(a);
  EXPECT_EQ(w.window()(0, 0), 1);
  EXPECT_EQ(w.window()(4, 0), 1);
  w.Push(b);
  EXPECT_EQ(w.window()(0, 0), 1);  // oldest
  EXPECT_EQ(w.window()(4, 0), 3);  // newest
  EXPECT_EQ(w.window()(5, 0), 4);
}

// The runner keeps the window once for every loop: reset at an episode start, pushed after;
// a switch to a policy of the same window sizes carries it over, to another restarts it.
TEST(PolicyRunner, ResetsPushesAndSwitchesBumplessly) {
  PolicyInfo info;
  info.method = "bc_oh";
  info.history = 2;
  info.obs_dim = 2;
  info.act_dim = 1;
  FcaOptions o;
  ApplyMethod("bc_oh", &o);
  o.width = 8;
  o.embedding = 4;
  Policy a(info, o, 1), b(info, o, 2);
  PolicyInfo longer = info;
  longer.history = 3;
  Policy c(longer, o, 3);
  PolicyRunner r(a);
  EXPECT_FALSE(r.started());
  const double x[2] = {1, 2}, y[2] = {3, 4}, z[2] = {5, 6};
  r.Observe(x, true);
  r.Observe(y, false);
  EXPECT_EQ(r.window()(0, 0), 1);  // oldest
  EXPECT_EQ(r.window()(2, 0), 3);  // newest
  const nn::Mat by_a = r.Act();
  EXPECT_EQ(by_a, nn::Mat(a.Act(r.window())));
  r.Switch(b);  // same sizes: the window carries over, b acts
  EXPECT_TRUE(r.started());
  r.Observe(z, false);
  EXPECT_EQ(r.window()(0, 0), 3);
  const nn::Mat by_b = r.Act();
  EXPECT_EQ(by_b, nn::Mat(b.Act(r.window())));
  EXPECT_NE(by_b, nn::Mat(a.Act(r.window())));
  r.Switch(c);  // a longer history: it starts again, edge-padded at the next observation
  EXPECT_FALSE(r.started());
  r.Observe(x, false);
  EXPECT_EQ(r.window().rows(), 6);
  EXPECT_EQ(r.window()(0, 0), 1);
  EXPECT_EQ(r.window()(4, 0), 1);
  r.Observe(y, true);  // an episode start resets
  EXPECT_EQ(r.window()(0, 0), 3);
}

class EveryMethod : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryMethod, OverfitsATinyDataset) {
  const data::DemoSet s = Synthetic(4, 12);
  TrainOptions o;
  o.method = GetParam();
  o.model.width = 32;
  o.model.embedding = 8;
  o.model.adam_ef.lr = 2e-3;
  o.model.adam_d.lr = 2e-3;
  o.model.alpha = 0.1;
  o.iterations = 2000;
  o.batch = 16;
  o.test_fraction = 0;
  o.report_every = 500;
  o.keep_from = 1500;
  o.lr_milestones = {1800};
  const std::string out = ::testing::TempDir() + "/tiny_" + GetParam() + ".ckpt";
  const TrainResult r = Train(s, o, out);
  EXPECT_EQ(r.kept.size(), 2u);  // 1500 and the final one
  // Evaluation-mode squared error on every window vs predicting the mean action.
  auto policy = Policy::Load(out);
  EXPECT_EQ(policy->info().method, GetParam());
  // ccil: the network on the whole window (its intervention, on a robot these synthetic
  // demonstrations do not come from, is tested on its own).
  if (GetParam() == "ccil") policy->model().SetGraphMask(nn::Mat::Ones(policy->info().input_dim(), 1));
  const data::Windows w = data::MakeWindows(s, {0, 1, 2, 3}, 2);
  const nn::Mat pred = policy->Act(w.obs);
  const double fit = (pred - w.act).squaredNorm() / w.size();
  const double baseline = (w.act.colwise() - w.act.rowwise().mean()).squaredNorm() / w.size();
  EXPECT_LT(fit, 0.1 * baseline) << GetParam() << ": " << fit << " vs constant " << baseline;
  for (const auto& p : r.kept) std::remove(p.c_str());
}

INSTANTIATE_TEST_SUITE_P(AllMethods, EveryMethod, ::testing::ValuesIn(MethodNames()));

// A small network (16 wide, 4-d embedding) on batches of 16: `iterations`, a report every
// `report_every`, checkpoints kept from `keep_from`.
TrainOptions SmallOptions(const std::string& method, int64_t iterations, int64_t report_every,
                          int64_t keep_from) {
  TrainOptions o;
  o.method = method;
  o.model.width = 16;
  o.model.embedding = 4;
  o.batch = 16;
  o.iterations = iterations;
  o.report_every = report_every;
  o.keep_from = keep_from;
  return o;
}

TEST(Train, ANonFiniteLossStopsTrainingAndNamesTheIteration) {
  data::DemoSet s = Synthetic(4, 12);
  s.episodes[1].actions(0, 5) = std::nan("");
  TrainOptions o = SmallOptions("bc_oh", 200, 5000, 280000);
  o.test_fraction = 0;
  const std::string out = ::testing::TempDir() + "/nan_train.ckpt";
  std::remove(out.c_str());
  try {
    Train(s, o, out);
    FAIL() << "a NaN action trained";
  } catch (const FailedPrecondition& e) {
    EXPECT_NE(std::string(e.what()).find("not finite at iteration"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::ifstream(out).good());  // no NaN policy written
}

TEST(Train, ABatchLargerThanTheTrainingSetOnlyWhenAllowed) {
  const data::DemoSet s = Synthetic(2, 12);  // 2 x 11 windows (t = 1..11)
  TrainOptions o = SmallOptions("bc_oh", 20, 10, 20);
  o.batch = 32;
  o.test_fraction = 0;
  const std::string out = ::testing::TempDir() + "/batch_over_data_" + std::to_string(::getpid()) + ".ckpt";
  std::remove(out.c_str());
  try {
    Train(s, o, out);
    FAIL() << "a batch of 32 trained on 22 windows";
  } catch (const InvalidArgument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("only 22 training windows for a batch of 32"), std::string::npos) << what;
    EXPECT_NE(what.find("allow_batch_over_data"), std::string::npos) << what;
  }
  EXPECT_FALSE(std::ifstream(out).good());
  o.allow_batch_over_data = true;
  const TrainResult r = Train(s, o, out);
  EXPECT_EQ(r.train_windows, 22);
  EXPECT_TRUE(std::ifstream(out).good());
  // The option is kept with the run's options, so a resumed run must set it the same way.
  EXPECT_TRUE(
      YAML::Load(nn::Checkpoint::Load(out).metadata)["extra"]["train"]["allow_batch_over_data"].as<bool>());
  std::remove(out.c_str());
}

TEST(Train, AnEmptyTestSplitHasNoTestLossToReport) {
  const data::DemoSet s = Synthetic(1, 12);  // one episode: the split by trajectory holds none out
  TrainOptions o = SmallOptions("bc_oh", 20, 10, 20);
  o.batch = 8;
  const std::string out = ::testing::TempDir() + "/empty_test_" + std::to_string(::getpid()) + ".ckpt";
  std::remove(out.c_str());
  TrainResult r = Train(s, o, out);
  EXPECT_EQ(r.test_windows, 0);
  EXPECT_TRUE(std::isnan(r.final_test_bc));
  EXPECT_EQ(TestLossText(r), "no test loss");
  r.test_windows = 5;
  r.final_test_bc = 0.01234;
  EXPECT_EQ(TestLossText(r), "test loss 0.0123");
  for (const std::string& k : r.kept) std::remove(k.c_str());
  for (const std::string& f : {out, TrainStatePath(out), TrainCurvePath(out)}) std::remove(f.c_str());
}

TEST(Train, OneRunPerOutputAndTheOutputCheckedFirst) {
  const data::DemoSet s = Synthetic(4, 30);
  TrainOptions o = SmallOptions("bc_oh", 300, 20, 200);
  const std::string dir = ::testing::TempDir() + "/one_run_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string out = dir + "/p.ckpt";
  const TrainResult first = Train(s, o, out);
  EXPECT_EQ(first.kept.size(), 6u);  // 200, 220, ..., 280, final
  EXPECT_TRUE(first.removed.empty());
  std::filesystem::copy_file(first.kept[0], dir + "/first_run.ckpt.keep");
  o.iterations = 100;
  o.keep_from = 60;
  const TrainResult second = Train(s, o, out);
  EXPECT_EQ(second.removed.size(), 5u);  // the first run's 200..280, gone before the new run starts
  EXPECT_NE(second.run_id, first.run_id);
  EXPECT_EQ(NumberedCheckpoints(out).size(), 2u);  // 60 and 80
  for (const auto& p : NumberedCheckpoints(out)) EXPECT_EQ(CheckpointRunId(p), second.run_id);
  EXPECT_EQ(eval::KeptCheckpoints(out), second.kept);  // what --average takes: this run's, final last
  // A stale sibling that survived (e.g. copied in later) is not averaged: another run id.
  std::filesystem::copy_file(dir + "/first_run.ckpt.keep", dir + "/p.10.ckpt");
  EXPECT_EQ(NumberedCheckpoints(out).size(), 3u);
  EXPECT_EQ(eval::KeptCheckpoints(out), second.kept);
  // An output that cannot be written fails before the first iteration, leaving nothing behind.
  o.iterations = 1000000;
  EXPECT_THROW(Train(s, o, dir), InvalidArgument);                          // a directory
  EXPECT_THROW(Train(s, o, dir + "/no/such/dir/p.ckpt"), InvalidArgument);  // a parent that is missing
  std::filesystem::remove_all(dir);
}

// The curve's lines without the two timing columns (it/s, elapsed).
std::vector<std::string> CurveWithoutTimes(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    for (int k = 0; k < 2; ++k) line = line.substr(0, line.find_last_of(','));
    lines.push_back(line);
  }
  return lines;
}

// A training state's content but what differs between two runs of the same training (its
// wall-clock seconds, run id and the paths of its kept checkpoints): kind, metadata and every
// tensor's bytes.
std::string StateWithoutTime(const std::string& path) {
  const nn::Checkpoint c = nn::Checkpoint::Load(path);
  YAML::Node meta = YAML::Load(c.metadata);
  EXPECT_TRUE(meta["extra"]["resume"]["seconds"].IsDefined()) << path;
  meta["extra"]["resume"].remove("seconds");
  meta["extra"]["resume"].remove("kept");
  meta["extra"].remove("run_id");
  std::string out = c.kind + "\n" + YAML::Dump(meta) + "\n";
  for (const auto& t : c.tensors) {
    out += t.name + ":";
    out.append(reinterpret_cast<const char*>(t.value.data()), sizeof(nn::Scalar) * t.value.size());
  }
  return out;
}

// 200 small iterations, a report every 20, checkpoints kept from 120.
TrainOptions ResumeOptions(const std::string& method) { return SmallOptions(method, 200, 20, 120); }

// Interrupted at N/2 and resumed, a run ends where the uninterrupted one ends, bit for bit:
// every method, the two-stage one across its stage boundary included.
TEST(Train, ResumedHalfWayEqualsAnUninterruptedRun) {
  const data::DemoSet s = Synthetic(4, 40);
  const std::string dir = ::testing::TempDir() + "/resume_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  for (const std::string method : {"bc_oh", "fca", "dropout_bc", "bc_oh_rnn", "fca_joint"}) {
    const TrainOptions o = ResumeOptions(method);
    const std::string whole = dir + "/whole_" + method + ".ckpt", parts = dir + "/parts_" + method + ".ckpt";
    const TrainResult uninterrupted = Train(s, o, whole);
    // Stopped after the report at 100 (for fca: one report before its stage 2 starts at 101).
    struct Stop {};
    EXPECT_THROW(Train(s, o, parts,
                       [](const TrainProgress& p) {
                         if (p.iteration == 100) throw Stop{};
                       }),
                 Stop);
    EXPECT_FALSE(std::filesystem::exists(parts));
    EXPECT_EQ(CurveWithoutTimes(TrainCurvePath(parts)).size(), 6u);  // header + 20..100
    const TrainResult resumed = Train(s, o, parts, nullptr, nullptr, true);
    EXPECT_EQ(resumed.run_id, CheckpointRunId(parts));
    // Its seconds count the run before the interruption too, and the curve's time goes on.
    EXPECT_GT(resumed.resumed_seconds, 0) << method;
    EXPECT_GT(resumed.seconds, resumed.resumed_seconds) << method;
    EXPECT_EQ(uninterrupted.resumed_seconds, 0);
    {
      std::ifstream curve(TrainCurvePath(parts));
      std::string line;
      std::getline(curve, line);
      double last = 0;
      while (std::getline(curve, line)) {
        const double elapsed = std::stod(line.substr(line.find_last_of(',') + 1));
        EXPECT_GE(elapsed, last) << method << ": " << line;
        last = elapsed;
      }
      EXPECT_NEAR(last, resumed.seconds, 0.5) << method;
    }
    ASSERT_EQ(resumed.kept.size(), uninterrupted.kept.size()) << method;
    for (size_t k = 0; k < resumed.kept.size(); ++k) {
      auto a = Policy::Load(uninterrupted.kept[k]), b = Policy::Load(resumed.kept[k]);
      const auto pa = a->model().Params(), pb = b->model().Params();
      ASSERT_EQ(pa.size(), pb.size());
      for (size_t i = 0; i < pa.size(); ++i) {
        EXPECT_TRUE(*pa[i].value == *pb[i].value) << method << " " << resumed.kept[k] << " " << pa[i].name;
      }
    }
    EXPECT_EQ(CurveWithoutTimes(TrainCurvePath(parts)), CurveWithoutTimes(TrainCurvePath(whole))) << method;
    EXPECT_TRUE(StateWithoutTime(TrainStatePath(parts)) == StateWithoutTime(TrainStatePath(whole))) << method;
  }
  // A state is resumed only by the run that wrote it.
  TrainOptions o = ResumeOptions("bc_oh");
  o.seed = 5;
  EXPECT_THROW(Train(s, o, dir + "/whole_bc_oh.ckpt", nullptr, nullptr, true), InvalidArgument);
  EXPECT_THROW(Train(s, o, dir + "/never_trained.ckpt", nullptr, nullptr, true), InvalidArgument);
  // Nor on a recording of the same seed and expert whose contents differ (as another
  // machine's rounding can make them): one action changed by 1e-12.
  data::DemoSet other = s;
  EXPECT_EQ(other.ContentHash(), s.ContentHash());
  other.episodes.back().actions(0, 3) += 1e-12;
  EXPECT_NE(other.ContentHash(), s.ContentHash());
  try {
    Train(other, ResumeOptions("bc_oh"), dir + "/whole_bc_oh.ckpt", nullptr, nullptr, true);
    ADD_FAILURE() << "resumed on other demonstrations";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("other contents"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

// A run interrupted under an older build, whose curve had no penalty column, resumes under
// today's header: the old lines get penalty 0 (what it was), and the curve is the one an
// uninterrupted run writes.
TEST(Train, AResumedCurveFromAnOlderBuildGetsTodaysColumns) {
  const data::DemoSet s = Synthetic(4, 40);
  const std::string dir = ::testing::TempDir() + "/old_curve_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const TrainOptions o = ResumeOptions("bc_oh");
  const std::string whole = dir + "/whole.ckpt", parts = dir + "/parts.ckpt";
  Train(s, o, whole);
  struct Stop {};
  EXPECT_THROW(Train(s, o, parts,
                     [](const TrainProgress& p) {
                       if (p.iteration == 100) throw Stop{};
                     }),
               Stop);
  // Rewrite the curve as the older build wrote it: without the sixth column (penalty).
  std::ifstream in(TrainCurvePath(parts));
  std::string older;
  for (std::string line; std::getline(in, line);) {
    size_t at = 0;
    for (int c = 0; c < 5; ++c) at = line.find(',', at) + 1;
    older += line.substr(0, at) + line.substr(line.find(',', at) + 1) + "\n";
  }
  in.close();
  ASSERT_EQ(older.substr(0, older.find('\n')),
            "iteration,bc,kl,adversary,d,total,test_bc,lr_factor,its_per_s,elapsed_s");
  std::ofstream(TrainCurvePath(parts), std::ios::trunc) << older;
  Train(s, o, parts, nullptr, nullptr, true);
  const auto curve = CurveWithoutTimes(TrainCurvePath(parts));
  EXPECT_EQ(curve.size(), 11u);  // header + 20..200
  EXPECT_EQ(curve, CurveWithoutTimes(TrainCurvePath(whole)));
  std::filesystem::remove_all(dir);
}

TEST(Methods, UnknownMethodListsTheKnownOnes) {
  FcaOptions o;
  try {
    ApplyMethod("gail", &o);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("fca_no_tca"), std::string::npos);
  }
}

// Each ablation of the paper's §5 switches off exactly its own parts of FCA.
TEST(Methods, EachAblationSwitchesOffItsOwnParts) {
  struct Parts {
    bool bottleneck, adversary, target_conditioned, two_stage;
  };
  const std::map<std::string, Parts> expected = {{"fca", {true, true, true, true}},
                                                 {"fca_joint", {true, true, true, false}},
                                                 {"fca_no_adversary", {true, false, true, true}},
                                                 {"fca_no_tca", {true, true, false, true}},
                                                 {"fca_no_ib", {false, true, true, false}},
                                                 {"fca_no_ib_no_tca", {false, true, false, false}},
                                                 {"bc_oh", {false, false, true, false}}};
  for (const auto& [method, parts] : expected) {
    FcaOptions o;
    ApplyMethod(method, &o);
    EXPECT_EQ(o.bottleneck, parts.bottleneck) << method;
    EXPECT_EQ(o.adversary, parts.adversary) << method;
    EXPECT_EQ(o.target_conditioned, parts.target_conditioned) << method;
    EXPECT_EQ(o.two_stage(), parts.two_stage) << method;
  }
}

// The registry holds every method of config/methods/, in the order --help lists them, and
// knows which are the paper's baselines.
TEST(Methods, TheRegistryListsEveryMethodOnce) {
  const std::vector<std::string> expected = {
      "bc_so", "bc_oh", "bc_oh_rnn", "dropout_bc", "fca", "fca_no_adversary", "fca_no_tca", "fca_no_ib",
      "fca_no_ib_no_tca", "fca_joint", "fca_frozen_encoder", "ccil", "keyframe", "palr", "palr_b64", "rap"};
  EXPECT_EQ(MethodNames(), expected);
  for (const std::string& m : expected) {
    EXPECT_EQ(IsBaseline(m), m == "bc_so" || m == "bc_oh" || m == "bc_oh_rnn" || m == "dropout_bc") << m;
  }
  EXPECT_FALSE(IsBaseline("dagger_100"));  // not a registered method: compared with BC-OH
  EXPECT_FALSE(IsBaseline("gail"));
  // The methods with an extra phase have their hooks; CCIL refuses Ant before a grid starts.
  EXPECT_TRUE(FindMethod("keyframe").hooks);
  EXPECT_TRUE(FindMethod("ccil").hooks);
  EXPECT_FALSE(FindMethod("fca").hooks);
  TrainOptions ccil;
  ccil.method = "ccil";
  EXPECT_THROW(FindMethod("ccil").check_robot("ant", ccil), InvalidArgument);
  EXPECT_NO_THROW(FindMethod("ccil").check_robot("hopper", ccil));
}

// A method is its own file: registered here, outside il/, with its own options and hooks, it
// trains through il::Train, which calls each hook, and its name goes into the policy.
struct CountingHooks : MethodHooks {
  explicit CountingHooks(std::map<std::string, int>* calls) : calls(calls) {}
  void Check(const data::DemoSet&) override { ++(*calls)["check"]; }
  void Prepare(const data::DemoSet&, const data::Windows& train) override {
    ++(*calls)["prepare"];
    (*calls)["windows"] = static_cast<int>(train.size());
  }
  bool BatchWeights(const std::vector<int64_t>& picked, nn::Mat* weights) override {
    ++(*calls)["batch"];
    nn::EnsureShape(*weights, 1, static_cast<int>(picked.size()));
    weights->setOnes();
    return true;
  }
  void Finish(const data::DemoSet&, Policy& policy, TrainResult* result) override {
    ++(*calls)["finish"];
    (*calls)["kept"] = static_cast<int>(result->kept.size());
    (*calls)["gru"] = policy.model().options().encoder == EncoderType::kGru;
  }
  std::map<std::string, int>* calls;
};

TEST(Methods, AMethodRegisteredInItsOwnFileTrains) {
  std::map<std::string, int> calls;
  RegisterMethod({"test_counting", MethodFamily::kSuccessor,
                  [](FcaOptions* o) {
                    WithoutBottleneckOrAdversary(o);
                    o->encoder = EncoderType::kGru;
                  },
                  [&calls](const TrainOptions&) { return std::make_unique<CountingHooks>(&calls); }, nullptr});
  const std::vector<std::string> names = MethodNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "test_counting"), names.end());
  const data::DemoSet s = Synthetic(4, 12);
  TrainOptions o = SmallOptions("test_counting", 30, 10, 20);
  o.test_fraction = 0;
  const std::string out = ::testing::TempDir() + "/test_counting_" + std::to_string(::getpid()) + ".ckpt";
  const TrainResult r = Train(s, o, out);
  UnregisterMethod("test_counting");
  EXPECT_THROW(FindMethod("test_counting"), InvalidArgument);
  EXPECT_EQ(calls["check"], 1);
  EXPECT_EQ(calls["prepare"], 1);
  EXPECT_EQ(calls["windows"], 4 * 11);
  EXPECT_EQ(calls["batch"], 30);
  EXPECT_EQ(calls["finish"], 1);
  EXPECT_EQ(calls["kept"], static_cast<int>(r.kept.size()));
  EXPECT_EQ(calls["gru"], 1);  // its options were applied
  EXPECT_EQ(Policy::Load(out)->info().method, "test_counting");
  for (const auto& p : r.kept) std::remove(p.c_str());
  std::remove(out.c_str());
}

TEST(ActionPredictability, CopiedActionsArePredictableRandomOnesAreNot) {
  Rng rng(5);
  std::vector<Eigen::MatrixXd> copy, noise;
  for (int e = 0; e < 10; ++e) {
    // Slowly varying actions: a_t = a_{t-1} + small steps (almost a copy of the past).
    Eigen::MatrixXd smooth(2, 200), iid(2, 200);
    smooth.col(0) << rng.Uniform(-1, 1), rng.Uniform(-1, 1);
    for (int t = 1; t < 200; ++t) {
      for (int i = 0; i < 2; ++i) smooth(i, t) = smooth(i, t - 1) + 0.01 * rng.Uniform(-1, 1);
    }
    for (int i = 0; i < iid.size(); ++i) iid.data()[i] = rng.Uniform(-1, 1);
    copy.push_back(smooth);
    noise.push_back(iid);
  }
  eval::PredictabilityOptions o;
  o.epochs = 300;  // the authors train 300 epochs
  o.batch = 256;
  const double smooth_mse = eval::ActionPredictabilityMse(copy, o);
  const double iid_mse = eval::ActionPredictabilityMse(noise, o);
  // i.i.d. uniform(-1, 1) in 2 dims cannot be predicted: the best is the mean, MSE = 2/3.
  EXPECT_NEAR(iid_mse, 2.0 / 3.0, 0.12);
  EXPECT_LT(smooth_mse, 0.05 * iid_mse) << smooth_mse << " vs " << iid_mse;
  EXPECT_THROW(eval::ActionPredictabilityMse({copy[0]}, o), InvalidArgument);
}

TEST(ActionPredictability, EqualSampleUsesExactlyTheBudgetAndSaysWhatIsMissing) {
  Rng rng(9);
  std::vector<Eigen::MatrixXd> noise;
  for (int e = 0; e < 10; ++e) {
    Eigen::MatrixXd iid(2, 101);
    for (int i = 0; i < iid.size(); ++i) iid.data()[i] = rng.Uniform(-1, 1);
    noise.push_back(iid);
  }
  eval::PredictabilityOptions o;
  o.epochs = 50;
  o.batch = 64;
  // 8 training episodes x 100 samples, 2 test episodes x 100.
  int train_missing = -1, test_missing = -1;
  eval::EqualSampleShortfall(noise, o, {700, 150}, &train_missing, &test_missing);
  EXPECT_EQ(train_missing, 0);
  EXPECT_EQ(test_missing, 0);
  eval::EqualSampleShortfall(noise, o, {900, 250}, &train_missing, &test_missing);
  EXPECT_EQ(train_missing, 100);
  EXPECT_EQ(test_missing, 50);
  EXPECT_THROW(eval::ActionPredictabilityEqualSample(noise, o, {900, 250}), InvalidArgument);
  const double a = eval::ActionPredictabilityEqualSample(noise, o, {700, 150});
  EXPECT_NEAR(a, 2.0 / 3.0, 0.2);                                             // noise stays unpredictable
  EXPECT_EQ(a, eval::ActionPredictabilityEqualSample(noise, o, {700, 150}));  // seeded
  // More episodes than needed do not change the training budget: the same number of samples.
  std::vector<Eigen::MatrixXd> more = noise;
  for (int e = 0; e < 10; ++e) more.push_back(noise[e]);
  EXPECT_NO_THROW(eval::ActionPredictabilityEqualSample(more, o, {700, 150}));
}

TEST(WindowSplit, DisjointSeededAndExactlySized) {
  const data::DemoSet s = Synthetic(5, 41);  // 5 x 40 windows
  const data::Windows all = data::MakeWindows(s, {0, 1, 2, 3, 4}, 2);
  data::Windows train, test, train2, test2;
  data::SplitWindows(all, 120, 50, 0, &train, &test);
  EXPECT_EQ(train.size(), 120);
  EXPECT_EQ(test.size(), 50);
  std::set<std::pair<int, int>> seen;
  for (int k = 0; k < train.size(); ++k) seen.insert({train.episode[k], train.step[k]});
  for (int k = 0; k < test.size(); ++k) EXPECT_EQ(seen.count({test.episode[k], test.step[k]}), 0u);
  // Windows of one episode land on both sides: the split is by window, not by trajectory.
  std::set<int> train_eps(train.episode.begin(), train.episode.end()),
      test_eps(test.episode.begin(), test.episode.end());
  int shared = 0;
  for (int e : test_eps) shared += static_cast<int>(train_eps.count(e));
  EXPECT_GT(shared, 0);
  data::SplitWindows(all, 120, 50, 0, &train2, &test2);
  EXPECT_EQ(train.obs, train2.obs);
  EXPECT_THROW(data::SplitWindows(all, 190, 20, 0, &train2, &test2), InvalidArgument);

  // The trainer's defaults: test = max(640, 0.2 x train) windows.
  const data::DemoSet big = Synthetic(4, 1001);
  TrainOptions o;
  o.split = data::DataSplit::kWindow;
  o.train_windows = 2000;
  MakeTrainTestWindows(big, o, &train, &test);
  EXPECT_EQ(train.size(), 2000);
  EXPECT_EQ(test.size(), 640);
  o.train_windows = 3300;
  MakeTrainTestWindows(big, o, &train, &test);
  EXPECT_EQ(test.size(), 660);
}

// Each window as its own one-window episode (DAgger's samples): the windows of the samples are
// the windows given, in their order, with every step's full state and reward carried along.
TEST(WindowSamples, GiveBackExactlyTheirWindows) {
  data::DemoSet s = Synthetic(4, 30);
  for (auto& ep : s.episodes) ep.rewards.setLinSpaced(ep.length(), 0.0, 1.0);
  for (int history : {1, 2, 3}) {
    const data::Windows all = data::MakeWindows(s, {0, 1, 2, 3}, history);
    data::Windows train, test;
    data::SplitWindows(all, 50, 10, 3, &train, &test);
    const data::DemoSet samples = data::WindowSamples(s, train, history);
    ASSERT_EQ(samples.episodes.size(), 50u);
    std::vector<int> every(50);
    for (int e = 0; e < 50; ++e) every[e] = e;
    const data::Windows back = data::MakeWindows(samples, every, history);
    ASSERT_EQ(back.size(), 50) << "history " << history;
    EXPECT_EQ(back.obs, train.obs);
    EXPECT_EQ(back.act, train.act);
    EXPECT_EQ(back.prev_act, train.prev_act);
    const int len = data::SampleLength(history);
    EXPECT_EQ(len, std::max(history, 2));
    for (int k = 0; k < 50; ++k) {
      const data::Episode& sample = samples.episodes[k];
      const data::Episode& src = s.episodes[train.episode[k]];
      ASSERT_EQ(sample.length(), len);
      EXPECT_EQ(sample.full, src.full.middleCols(train.step[k] - len + 1, len));
      EXPECT_EQ(sample.rewards(len - 1), src.rewards(train.step[k]));
    }
  }
  // A window that does not come from the set is refused, naming it.
  data::Windows w = data::MakeWindows(s, {0}, 2);
  w.episode[3] = 7;
  try {
    data::WindowSamples(s, w, 2);
    ADD_FAILURE() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("window 3 comes from episode 7"), std::string::npos) << e.what();
  }
}

TEST(ScalarStatistics, OneMeanAndStdOverEveryElement) {
  nn::Mat x(2, 3);
  x << 1, 2, 3, 5, 6, 7;  // elements 1 2 3 5 6 7: mean 4, variance 28/6
  nn::Mat mean, std;
  data::ScalarStatistics(x, 640, 0, &mean, &std);
  ASSERT_EQ(mean.rows(), 2);
  EXPECT_FLOAT_EQ(mean(0, 0), 4);
  EXPECT_FLOAT_EQ(mean(1, 0), 4);
  EXPECT_NEAR(std(0, 0), std::sqrt(28.0 / 6.0), 1e-6);
  EXPECT_EQ(std(1, 0), std(0, 0));
}

TEST(TwoStage, StageOneThenIbFOnTheStageOneEncoder) {
  const data::DemoSet s = Synthetic(4, 40);
  for (const std::string method : {"fca", "fca_frozen_encoder"}) {
    const TrainOptions o = SmallOptions(method, 400, 100, 100);
    const std::string out = ::testing::TempDir() + "/two_stage_" + method + ".ckpt";
    const TrainResult r = Train(s, o, out);
    ASSERT_EQ(r.kept.size(), 4u);  // 100, 200, 300, final
    auto at200 = Policy::Load(r.kept[1]), at300 = Policy::Load(r.kept[2]);
    EXPECT_EQ(at200->model().stage(), 1) << method;  // stage 1 ends at 0.5 x 400
    EXPECT_EQ(at300->model().stage(), 2) << method;
    std::vector<nn::Param> e200 = at200->model().encoder().Params(), e300 = at300->model().encoder().Params();
    bool same = true;
    for (size_t i = 0; i < e200.size(); ++i) same = same && *e200[i].value == *e300[i].value;
    EXPECT_EQ(same, method == "fca_frozen_encoder") << method << ": E in stage 2";
    for (const auto& p : r.kept) std::remove(p.c_str());
  }
}

TEST(TwoStage, TheBottleneckModuleStartsAsTheIdentity) {
  FcaOptions o;
  o.ib_recipe = IbRecipe::kTwoStage;
  o.width = 16;
  o.embedding = 4;
  FcaModel m(6, 2, o, 3);
  Rng rng(4);
  nn::Mat x(6, 32), a(2, 32), ap(2, 32);
  for (int i = 0; i < x.size(); ++i) x.data()[i] = static_cast<float>(rng.Normal());
  for (int i = 0; i < a.size(); ++i) a.data()[i] = ap.data()[i] = static_cast<float>(rng.Normal());
  for (int k = 0; k < 20; ++k) m.TrainStep(x, a, ap);
  const nn::Mat before = m.Act(x);
  m.BeginStage2();
  EXPECT_EQ(m.Act(x), before);  // mu = e_t: F sees what it was trained on
  EXPECT_THROW(m.BeginStage2(), FailedPrecondition);
  FcaOptions joint = o;
  joint.ib_recipe = IbRecipe::kJoint;
  FcaModel j(6, 2, joint, 3);
  EXPECT_THROW(j.BeginStage2(), FailedPrecondition);
}

}  // namespace
}  // namespace copycat::il

namespace copycat::il {
namespace {

// Iteration counts are bounded, so the quantities scaled by them (report interval, the start
// of the kept checkpoints) cannot overflow; the scaling itself is exact at the bound.
TEST(Train, IterationCountsAreBoundedAndScaleWithoutOverflow) {
  EXPECT_THROW(ResolveTrainOptions("bc_oh", "", "hopper", kMaxIterations + 1), InvalidArgument);
  EXPECT_THROW(ResolveTrainOptions("bc_oh", "", "hopper", 3000000000000000LL), InvalidArgument);
  const TrainOptions o = ResolveTrainOptions("bc_oh", "", "hopper", kMaxIterations);
  EXPECT_EQ(o.iterations, kMaxIterations);
  EXPECT_EQ(o.keep_from, 280000LL * kMaxIterations / 300000);
  EXPECT_EQ(o.report_every, 5000LL * kMaxIterations / 300000);
  TrainOptions big = o;
  big.iterations = kMaxIterations + 1;
  EXPECT_THROW(big.Validate(), InvalidArgument);
}

}  // namespace
}  // namespace copycat::il

namespace copycat::il {
namespace {

// The curve's lr_factor column by iteration.
std::map<int64_t, double> CurveFactors(const std::string& curve) {
  std::ifstream in(curve);
  std::string line;
  std::getline(in, line);
  std::map<int64_t, double> f;
  while (std::getline(in, line)) {
    std::vector<std::string> v;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) v.push_back(x);
    f[std::stoll(v[0])] = std::stod(v[8]);  // iteration, ..., lr_factor (column 9)
  }
  return f;
}

// Stage 2 of FCA's two-stage recipe is a phase of its own: it enters at stage1_end + 1 with
// its schedule's factor 1 (read back from the optimisers), after stage 1 ended decayed, and
// decays again by its own end. A run resumed inside stage 2 continues at the factor there.
TEST(Train, EachPhaseStartsItsOwnScheduleAndAResumeContinuesIt) {
  const data::DemoSet s = Synthetic(4, 30);
  TrainOptions o = SmallOptions("fca", 60, 1, 1000);
  const std::string dir = ::testing::TempDir() + "/phases_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  Train(s, o, dir + "/whole.ckpt");
  const std::map<int64_t, double> f = CurveFactors(TrainCurvePath(dir + "/whole.ckpt"));
  ASSERT_EQ(f.size(), 60u);
  EXPECT_DOUBLE_EQ(f.at(1), 1.0);
  EXPECT_NEAR(f.at(30), 0.01, 1e-12);  // stage 1: decays at 10 and 20 (the third at its end)
  EXPECT_DOUBLE_EQ(f.at(31), 1.0);     // stage 2 enters at its own start
  EXPECT_NEAR(f.at(41), 0.1, 1e-12);
  EXPECT_NEAR(f.at(60), 0.01, 1e-12);
  // Stopped after iteration 45 and resumed: the same factors from 46 on.
  struct Stop {};
  EXPECT_THROW(Train(s, o, dir + "/parts.ckpt",
                     [](const TrainProgress& p) {
                       if (p.iteration == 45) throw Stop{};
                     }),
               Stop);
  Train(s, o, dir + "/parts.ckpt", nullptr, nullptr, /*resume=*/true);
  const std::map<int64_t, double> g = CurveFactors(TrainCurvePath(dir + "/parts.ckpt"));
  EXPECT_EQ(g, f);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace copycat::il

namespace copycat::il {
namespace {

// train.precision: bf16 (nn/gemm.h). Where the CPU has AVX512_BF16 it trains in bf16, the same
// seed twice gives the same bits, and the weights differ from fp32's by rounding only. Without
// it (switched off here, as on a CPU without AVX512_BF16) the run is refused naming the
// fallback option, and with that option it trains in fp32 and says so in its result.
TEST(Train, Bf16TrainsReproduciblyWhereTheCpuHasItAndIsRefusedOrFallsBackElsewhere) {
  const data::DemoSet s = Synthetic(4, 40);
  TrainOptions o = SmallOptions("fca", 200, 100, 200);
  o.batch = 16;
  o.model.width = 32;
  o.model.embedding = 16;
  const std::string dir = ::testing::TempDir() + "/bf16_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  auto weights = [](const std::string& path) {
    const nn::Checkpoint c = nn::Checkpoint::Load(path);
    std::vector<float> all;
    for (const auto& t : c.tensors) all.insert(all.end(), t.value.data(), t.value.data() + t.value.size());
    return all;
  };
  const TrainResult fp32 = Train(s, o, dir + "/fp32.ckpt");
  EXPECT_EQ(nn::Precision::kFp32, fp32.precision);
  o.precision = nn::Precision::kBf16;
  if (nn::Bf16Available()) {
    const TrainResult a = Train(s, o, dir + "/a.ckpt");
    const TrainResult b = Train(s, o, dir + "/b.ckpt");
    EXPECT_EQ(nn::Precision::kBf16, a.precision);
    const std::vector<float> wa = weights(dir + "/a.ckpt"), wb = weights(dir + "/b.ckpt"),
                             w32 = weights(dir + "/fp32.ckpt");
    ASSERT_EQ(wa.size(), w32.size());
    EXPECT_EQ(wa, wb) << "the same seed in bf16 gave other weights";
    double diff = 0, norm = 0;
    for (size_t i = 0; i < wa.size(); ++i) diff += std::pow(wa[i] - w32[i], 2), norm += std::pow(w32[i], 2);
    EXPECT_GT(diff, 0) << "bf16 trained bit-identically to fp32: the products did not change";
    EXPECT_LT(std::sqrt(diff), 0.1 * std::sqrt(norm));
    EXPECT_LT(a.final_test_bc, 2 * fp32.final_test_bc + 0.05);
    EXPECT_EQ("bf16", YAML::Load(nn::Checkpoint::Load(dir + "/a.ckpt").metadata)["extra"]["train"]["precision"]
                          .as<std::string>());
  }
  nn::SetBf16Enabled(false);
  try {
    Train(s, o, dir + "/refused.ckpt");
    ADD_FAILURE() << "bf16 trained without AVX512_BF16";
  } catch (const FailedPrecondition& e) {
    EXPECT_NE(std::string(e.what()).find("allow_precision_fallback"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/refused.ckpt"));
  o.allow_precision_fallback = true;
  const TrainResult r = Train(s, o, dir + "/fallback.ckpt");
  nn::SetBf16Enabled(true);
  EXPECT_EQ(nn::Precision::kFp32, r.precision);
  EXPECT_EQ(weights(dir + "/fallback.ckpt"), weights(dir + "/fp32.ckpt"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace copycat::il
