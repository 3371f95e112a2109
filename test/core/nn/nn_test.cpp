#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "copycat/common/check.h"
#include "copycat/il/fca.h"
#include "copycat/nn/adam.h"
#include "copycat/nn/checkpoint.h"
#include "copycat/nn/layers.h"
#include "copycat/nn/loss.h"
#include "copycat/nn/mlp.h"

namespace copycat::nn {
namespace {

TEST(Adam, MatchesHandComputedSteps) {
  Mat w(1, 1), g(1, 1);
  w << 1.0f;
  Adam adam({{"w", &w, &g}}, AdamOptions{0.1, 0.5, 0.999, 1e-8});
  // Step 1, g = 2: m = 1, v = 0.004; m_hat = 2, v_hat = 4 -> w -= 0.1 * 2 / (2 + 1e-8).
  g << 2.0f;
  adam.Step();
  EXPECT_NEAR(w(0, 0), 1.0 - 0.1 * 2.0 / (2.0 + 1e-8), 1e-6);
  // Step 2, g = -1: m = 0.5*1 + 0.5*(-1) = 0; the step is 0.
  g << -1.0f;
  const float before = w(0, 0);
  adam.Step();
  EXPECT_NEAR(w(0, 0), before, 1e-7);
  // Step 3, g = 1: m = 0.5; v = 0.999*(0.999*0.004 + 0.001) + 0.001.
  g << 1.0f;
  const double m = 0.5, v = 0.999 * (0.999 * 0.004 + 0.001) + 0.001;
  const double m_hat = m / (1 - std::pow(0.5, 3)), v_hat = v / (1 - std::pow(0.999, 3));
  const float before3 = w(0, 0);
  adam.Step();
  EXPECT_NEAR(w(0, 0), before3 - 0.1 * m_hat / (std::sqrt(v_hat) + 1e-8), 1e-6);
  EXPECT_EQ(adam.steps(), 3);
}

TEST(StepSchedule, DecaysAtMilestones) {
  const StepSchedule s = StepSchedule::ThreeDecays(300000);
  EXPECT_DOUBLE_EQ(s.Factor(0), 1.0);
  EXPECT_DOUBLE_EQ(s.Factor(99999), 1.0);
  EXPECT_NEAR(s.Factor(100000), 0.1, 1e-15);
  EXPECT_NEAR(s.Factor(250000), 0.01, 1e-15);
  EXPECT_NEAR(s.Factor(300000), 0.001, 1e-15);
}

TEST(BatchNorm, TrainUsesBatchStatisticsEvalUsesRunningOnes) {
  LayerSpec spec;
  spec.type = LayerType::kBatchNorm;
  spec.momentum = 0.1;
  BatchNorm bn(spec, 2);
  Mat x(2, 4);
  x << 1, 2, 3, 4, 10, 10, 10, 14;
  const Mat y = bn.Forward(x, Mode::kTrain);
  // Row 0: mean 2.5, biased var 1.25.
  EXPECT_NEAR(y(0, 0), (1 - 2.5) / std::sqrt(1.25 + 1e-5), 1e-5);
  EXPECT_NEAR(y.row(0).mean(), 0.0, 1e-6);
  // Running stats: 0.9 * init + 0.1 * batch (unbiased var 5/3 for row 0).
  EXPECT_NEAR(bn.running_mean()(0, 0), 0.25, 1e-6);
  EXPECT_NEAR(bn.running_var()(0, 0), 0.9 + 0.1 * (5.0 / 3.0), 1e-6);
  for (int i = 0; i < 200; ++i) bn.Forward(x, Mode::kTrain);
  const Mat e = bn.Forward(x, Mode::kEval);
  const double rm = bn.running_mean()(1, 0), rv = bn.running_var()(1, 0);
  EXPECT_NEAR(rm, 11.0, 1e-3);
  EXPECT_NEAR(e(1, 3), (14 - rm) / std::sqrt(rv + 1e-5), 1e-4);
  // Evaluation does not touch the running statistics.
  bn.Forward(x, Mode::kEval);
  EXPECT_EQ(bn.running_mean()(1, 0), rm);
}

TEST(Dropout, KeepRateScaleAndSlice) {
  Rng rng(1);
  LayerSpec spec;
  spec.type = LayerType::kDropout;
  spec.p = 0.25;
  spec.slice_begin = 10;
  Dropout drop(spec, 20, rng);
  const Mat x = Mat::Ones(20, 5000);
  const Mat y = drop.Forward(x, Mode::kTrain);
  EXPECT_EQ(y.topRows(10), x.topRows(10));  // outside the slice: untouched
  const auto slice = y.bottomRows(10).array();
  const double kept = (slice != 0).cast<double>().mean();
  EXPECT_NEAR(kept, 0.75, 0.01);                                    // 50000 draws: 4 sigma is ~0.008
  EXPECT_TRUE(((slice == 0.0f) || (slice == 1.0f / 0.75f)).all());  // kept entries scaled by 1/(1-p)
  EXPECT_NEAR(y.bottomRows(10).mean(), 1.0, 0.015);                 // inverted dropout keeps the mean
  EXPECT_EQ(drop.Forward(x, Mode::kEval), x);
}

TEST(Loss, SquaredErrorSumsOverDimsAndAveragesOverBatch) {
  Mat p(2, 2), t(2, 2), g;
  p << 1, 2, 3, 4;
  t << 0, 0, 0, 0;
  // columns (1,3) and (2,4): (1 + 9 + 4 + 16) / 2 = 15
  EXPECT_DOUBLE_EQ(SquaredErrorLoss(p, t, &g), 15.0);
  EXPECT_FLOAT_EQ(g(1, 1), 2 * 4 / 2.0f);
}

TEST(Loss, GaussianLikelihoodKlAndEntropy) {
  Mat mean(2, 1), log_std(2, 1), a(2, 1), lp;
  mean << 0, 1;
  log_std << 0, std::log(2.0f);
  a << 1, 1;
  GaussianLogLikelihood(mean, log_std, a, &lp);
  const double expect = -0.5 * 1.0 - std::log(2.0) - std::log(2 * M_PI);
  EXPECT_NEAR(lp(0, 0), expect, 1e-5);
  EXPECT_NEAR(GaussianKl(mean, log_std, mean, log_std), 0.0, 1e-7);
  Mat mean2 = mean;
  mean2(0, 0) = 1;
  // Only dim 0 moved by 1 with std 1: KL = 1/2.
  EXPECT_NEAR(GaussianKl(mean, log_std, mean2, log_std), 0.5, 1e-6);
  EXPECT_NEAR(GaussianEntropy(log_std), std::log(2.0) + 2 * 0.5 * std::log(2 * M_PI * M_E), 1e-5);
}

il::FcaOptions SmallFca() {
  il::FcaOptions o;
  o.width = 32;
  o.embedding = 8;
  return o;
}

TEST(Fca, SameSeedGivesBitIdenticalTraining) {
  auto run = [](uint64_t seed) {
    il::FcaModel m(10, 3, SmallFca(), seed);
    Rng rng(4);
    Mat x(10, 16), a(3, 16), ap(3, 16);
    for (int it = 0; it < 20; ++it) {
      for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = rng.Uniform(-1, 1);
      a = x.topRows(3);
      ap = x.middleRows(3, 3);
      m.TrainStep(x, a, ap);
    }
    Vec flat;
    FlattenValues(m.Params(), &flat);
    return flat;
  };
  EXPECT_EQ(run(1), run(1));
  EXPECT_NE(run(1), run(2));
}

TEST(Fca, BcOverfitsATinyDataset) {
  il::FcaOptions o = SmallFca();
  o.bottleneck = false;
  o.adversary = false;
  o.adam_ef.lr = 1e-3;
  il::FcaModel m(10, 3, o, 0);
  Rng rng(9);
  Mat x(10, 8), a(3, 8), ap(3, 8);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = rng.Uniform(-1, 1);
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = rng.Uniform(-1, 1);
  ap.setZero();
  const double first = m.TrainStep(x, a, ap).bc;
  double last = first;
  for (int it = 0; it < 1500; ++it) last = m.TrainStep(x, a, ap).bc;
  EXPECT_LT(last, 0.01 * first) << first << " -> " << last;
}

std::string TempPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }

Checkpoint SampleCheckpoint(il::FcaModel& m) {
  Checkpoint c;
  c.kind = "policy/fca";
  c.metadata = "obs_mode: positions\nhistory: 2\n";
  m.SaveTensors(&c);
  return c;
}

TEST(Checkpoint, RoundTripIsBitExact) {
  il::FcaModel m(10, 3, SmallFca(), 5);
  const std::string path = TempPath("roundtrip.ckpt");
  SampleCheckpoint(m).Save(path);
  const Checkpoint back = Checkpoint::Load(path);
  EXPECT_EQ(back.kind, "policy/fca");
  EXPECT_EQ(back.metadata, "obs_mode: positions\nhistory: 2\n");
  il::FcaModel other(10, 3, SmallFca(), 99);
  other.LoadTensors(back);
  Vec a, b;
  FlattenValues(m.Params(), &a);
  FlattenValues(other.Params(), &b);
  EXPECT_EQ(a, b);
  Mat x = Mat::Random(10, 1);
  EXPECT_EQ(m.Act(x), other.Act(x));
  std::remove(path.c_str());
}

std::string LoadError(const std::string& bytes) {
  const std::string path = TempPath("bad.ckpt");
  std::ofstream(path, std::ios::binary) << bytes;
  try {
    Checkpoint::Load(path);
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

TEST(Checkpoint, BadFilesFailWithClearErrors) {
  il::FcaModel m(10, 3, SmallFca(), 5);
  const std::string good = SampleCheckpoint(m).Serialize();
  EXPECT_NE(LoadError(good.substr(0, good.size() / 2)).find("checksum mismatch"), std::string::npos);
  EXPECT_NE(LoadError(good.substr(0, 20)).find("truncated"), std::string::npos);
  std::string flipped = good;
  flipped[flipped.size() / 2] ^= 0x10;
  EXPECT_NE(LoadError(flipped).find("corrupted"), std::string::npos);
  EXPECT_NE(LoadError("hello, I am not a checkpoint at all").find("bad magic"), std::string::npos);
  std::string version = good;
  version[12] = 9;  // the version field follows the 12 magic bytes
  EXPECT_NE(LoadError(version).find("format version 9"), std::string::npos);
  // A blob whose compressed bytes were damaged is caught (the checksum is recomputed to
  // reach the decompression check).
  Checkpoint with_blob;
  with_blob.kind = "test";
  with_blob.blobs.emplace_back("state", std::string(10000, 'x'));
  std::string bytes = with_blob.Serialize();
  const std::string back_ok = with_blob.Serialize();
  EXPECT_EQ(Checkpoint::Parse(back_ok, "ok").Blob("state"), std::string(10000, 'x'));
  bytes[bytes.size() - 12] ^= 0x55;  // inside the compressed stream
  const uint64_t sum = Fnv1a(bytes.data(), bytes.size() - 8);
  std::memcpy(&bytes[bytes.size() - 8], &sum, 8);
  EXPECT_NE(LoadError(bytes).find("does not decompress"), std::string::npos) << LoadError(bytes);
  try {
    Checkpoint::Load(TempPath("does_not_exist.ckpt"));
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("cannot be opened"), std::string::npos);
  }
}

TEST(Checkpoint, NonFiniteWeightsAndOversizedClaimsAreRefusedBeforeUse) {
  // A NaN weight: refused at load, naming the tensor.
  Checkpoint nan_ckpt;
  nan_ckpt.kind = "test";
  Mat w = Mat::Ones(2, 3);
  w(1, 2) = std::nanf("");
  nan_ckpt.Add("E.0.weight", w);
  const std::string nan_err = LoadError(nan_ckpt.Serialize());
  EXPECT_NE(nan_err.find("tensor 'E.0.weight' holds a non-finite value"), std::string::npos) << nan_err;
  // A blob that claims 2 GiB from a few compressed bytes: refused before allocating.
  Checkpoint blob;
  blob.kind = "test";
  blob.blobs.emplace_back("state", std::string(100, 'x'));
  std::string bytes = blob.Serialize();
  const size_t at = bytes.find("state") + 5;  // the raw size follows the blob name
  uint64_t claim = 0;
  std::memcpy(&claim, &bytes[at], 8);
  ASSERT_EQ(claim, 100u);
  claim = uint64_t{2} << 30;
  std::memcpy(&bytes[at], &claim, 8);
  const uint64_t sum = Fnv1a(bytes.data(), bytes.size() - 8);
  std::memcpy(&bytes[bytes.size() - 8], &sum, 8);
  const std::string blob_err = LoadError(bytes);
  EXPECT_NE(blob_err.find("blob 'state' claims 2147483648 bytes"), std::string::npos) << blob_err;
  // A tensor shape whose data is not in the file: refused before allocating.
  Checkpoint shape;
  shape.kind = "test";
  shape.Add("t", Mat::Ones(4, 4));
  std::string sb = shape.Serialize();
  const size_t rows_at = sb.find('t', sb.find("test") + 4) + 1;  // rows follow the tensor name
  const uint64_t big_rows = 12000;
  std::memcpy(&sb[rows_at], &big_rows, 8);
  const uint64_t sum2 = Fnv1a(sb.data(), sb.size() - 8);
  std::memcpy(&sb[sb.size() - 8], &sum2, 8);
  const std::string shape_err = LoadError(sb);
  EXPECT_NE(shape_err.find("truncated: tensor data"), std::string::npos) << shape_err;
}

TEST(Checkpoint, MismatchedModelIsRejectedByTensorName) {
  il::FcaModel m(10, 3, SmallFca(), 5);
  const Checkpoint c = SampleCheckpoint(m);
  il::FcaModel wider_input(12, 3, SmallFca(), 5);
  try {
    wider_input.LoadTensors(c);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("'E.0.weight' is 32x10; expected 32x12"), std::string::npos)
        << e.what();
  }
  il::FcaOptions no_ib = SmallFca();
  no_ib.bottleneck = false;
  il::FcaModel other(10, 3, no_ib, 5);
  EXPECT_THROW(other.LoadTensors(c), InvalidArgument);
}

}  // namespace
}  // namespace copycat::nn

#include "copycat/il/policy.h"

namespace copycat::il {
namespace {

TEST(PolicyCheckpoint, HoldsInfoNormaliserAndOptions) {
  PolicyInfo info;
  info.method = "fca";
  info.robot = "walker2d";
  info.obs_dim = 8;
  info.act_dim = 6;
  FcaOptions o;
  o.width = 24;
  o.embedding = 6;
  o.d_noise_std = 1.5;
  Policy p(info, o, 3);
  p.normalizer().mean.setConstant(0.5f);
  p.normalizer().std.setConstant(2.0f);
  const std::string path = ::testing::TempDir() + "/policy.ckpt";
  p.Save(path, "seed: 3\n");
  auto back = Policy::Load(path);
  EXPECT_EQ(back->info().robot, "walker2d");
  EXPECT_EQ(back->info().history, 2);
  EXPECT_EQ(back->info().obs_mode, sim::ObsMode::kPositions);
  EXPECT_EQ(back->model().options().width, 24);
  EXPECT_EQ(back->model().options().d_noise_std, 1.5);
  const nn::Mat w = nn::Mat::Random(16, 3);
  EXPECT_EQ(p.Act(w), back->Act(w));
  try {
    back->Act(nn::Mat::Random(10, 1));
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("has 10 values; expected 16 (2 x 8)"), std::string::npos)
        << e.what();
  }
}

TEST(PolicyCheckpoint, RejectsOtherKindsAndBadMetadata) {
  nn::Checkpoint c;
  c.kind = "expert/trpo";
  c.source = "x.ckpt";
  EXPECT_THROW(Policy::FromCheckpoint(c), InvalidArgument);
  c.kind = "policy/fca";
  c.metadata = "policy: {obs_dim: 5, act_dim: 3, colour: red}\n";
  try {
    Policy::FromCheckpoint(c);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key 'colour'"), std::string::npos) << e.what();
  }
}

struct Holder {
  std::vector<nn::LayerSpec> layers;
  template <typename S, typename V>
  static void Fields(S& s, V& v) {
    v("layers", s.layers);
  }
  void Validate() const {}
};

TEST(MlpConfig, LayersLoadFromYaml) {
  const YAML::Node node = YAML::Load(
      "- {type: linear, out: 16, bias: false}\n- {type: batch_norm}\n- {type: leaky_relu, slope: 0.1}\n"
      "- {type: dropout, p: 0.2, slice_begin: 2}\n- {type: linear, out: 3}\n");
  YAML::Node root;
  root["layers"] = node;
  const Holder h = LoadOptions<Holder>(root, "mlp");
  ASSERT_EQ(h.layers.size(), 5u);
  EXPECT_EQ(h.layers[2].slope, 0.1);
  Rng rng(0);
  nn::Mlp mlp(h.layers, 8, rng);
  EXPECT_EQ(mlp.out_dim(), 3);
  EXPECT_EQ(mlp.Forward(nn::Mat::Random(8, 4), nn::Mode::kTrain).cols(), 4);
  root["layers"][1]["tpye"] = "x";
  EXPECT_THROW(LoadOptions<Holder>(root, "mlp"), InvalidArgument);
}

}  // namespace
}  // namespace copycat::il
