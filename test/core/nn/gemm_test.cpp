// The Linear layer's products (nn/gemm.h) against a float64 Eigen reference, over shapes
// that hit every block size, masked row tail and column tail of the own kernel.
#include "copycat/nn/gemm.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <tuple>
#include <utility>
#include <vector>

#include "copycat/nn/adam.h"
#include "copycat/nn/checkpoint.h"
#include "copycat/nn/layers.h"
#include "copycat/nn/mlp.h"
#include "copycat/nn/random.h"

namespace copycat::nn {
namespace {

using MatD = Eigen::MatrixXd;

Mat RandomMat(Eigen::Index r, Eigen::Index c, unsigned seed) {
  std::srand(seed);
  return Mat::Random(r, c);
}

// |got - want| <= tol * (1 + |want|) everywhere, tol scaled with the inner size.
void ExpectNear(const Mat& got, const MatD& want, Eigen::Index inner, const std::string& what) {
  ASSERT_EQ(got.rows(), want.rows()) << what;
  ASSERT_EQ(got.cols(), want.cols()) << what;
  const double tol = 2e-7 * (static_cast<double>(inner) + 4);
  for (Eigen::Index j = 0; j < want.cols(); ++j) {
    for (Eigen::Index i = 0; i < want.rows(); ++i) {
      ASSERT_NEAR(got(i, j), want(i, j), tol * (1 + std::abs(want(i, j))))
          << what << " at (" << i << ", " << j << ")";
    }
  }
}

void CheckShape(int m, int n, int k) {
  const std::string shape =
      std::to_string(m) + "x" + std::to_string(n) + " (inner " + std::to_string(k) + ")";
  const Mat a = RandomMat(m, k, 1), b = RandomMat(k, n, 2), bt = RandomMat(n, k, 3);
  const MatD ad = a.cast<double>(), bd = b.cast<double>(), btd = bt.cast<double>();

  Mat c(1, 1);  // wrong shape on purpose: resized
  MatMul(a, b, &c);
  ExpectNear(c, ad * bd, k, "A B " + shape);

  MatMulTransB(a, bt, &c);
  ExpectNear(c, ad * btd.transpose(), k, "A B^T " + shape);

  // A^T B with A k x m: C is m x n.
  const Mat at = RandomMat(k, m, 5);
  TransAScratch scratch;
  MatMulTransA(at, b, &c, &scratch);
  ExpectNear(c, at.cast<double>().transpose() * bd, k, "A^T B " + shape);
  MatMulTransA(at, b, &c, &scratch);  // again with the scratch sized: same result
  ExpectNear(c, at.cast<double>().transpose() * bd, k, "A^T B (reused scratch) " + shape);
}

// Every kernel built into this binary (on an AVX-512 machine: Eigen, AVX2 and AVX-512),
// restoring the default afterwards.
class EachKernel : public ::testing::Test {
 protected:
  void TearDown() override { SetGemmKernel(AvailableGemmKernels().back()); }
};

TEST_F(EachKernel, EveryShapeMatchesTheReference) {
  for (GemmKernel kernel : AvailableGemmKernels()) {
    SetGemmKernel(kernel);
    SCOPED_TRACE(Name(kernel));
    for (int m : {1, 3, 7, 8, 9, 15, 16, 17, 24, 31, 47, 48, 49, 64, 100, 128, 300}) {
      for (int n : {1, 5, 6, 7, 8, 9, 13, 64, 65}) {
        for (int k : {1, 7, 8, 10, 103, 300}) {
          CheckShape(m, n, k);
          if (HasFatalFailure()) return;
        }
      }
    }
  }
}

// An A whose columns lie 1024 floats or more apart is copied into panels before the blocks
// read it (HSCIC's n x n products; A^T B at a batch of 1024). The tails of every block shape
// against the reference, and the rows the panels hold bit-identical to the same rows of A read
// in place (from a copy with fewer rows, below the packing stride). The bits are the own
// kernels' promise: Eigen's product packs nothing of ours and promises no such bits (built for
// AVX-512, its 1031-row and 1000-row products differed in the last bits).
TEST_F(EachKernel, PackedPanelsOfALargeAMatchTheReferenceAndTheUnpackedBits) {
  for (GemmKernel kernel : AvailableGemmKernels()) {
    SetGemmKernel(kernel);
    SCOPED_TRACE(Name(kernel));
    // m >= 1024: A packed in A B and A B^T; n >= 1024: B^T packed in A B^T, and A^T B's
    // transposed product packs its A.
    for (const auto& [m, n] : std::vector<std::pair<int, int>>{
             {1024, 5}, {1031, 13}, {1087, 5}, {17, 1024}, {40, 1031}, {1030, 1030}}) {
      CheckShape(m, n, 37);
      if (HasFatalFailure()) return;
    }
    if (kernel == GemmKernel::kEigen) continue;
    const Mat a = RandomMat(1031, 300, 11), b = RandomMat(300, 13, 12);
    const Mat top = a.topRows(1000);  // lda 1000: read in place
    Mat packed, in_place;
    MatMul(a, b, &packed);
    MatMul(top, b, &in_place);
    ASSERT_EQ(in_place.rows(), 1000);
    Mat rows = packed.topRows(1000);
    EXPECT_EQ(0, std::memcmp(rows.data(), in_place.data(), sizeof(Scalar) * in_place.size()));
    // The same for B^T's rows in A B^T.
    const Mat x = RandomMat(40, 300, 13), bt = RandomMat(1031, 300, 14);
    const Mat bt_top = bt.topRows(1000);
    MatMulTransB(x, bt, &packed);
    MatMulTransB(x, bt_top, &in_place);
    ASSERT_EQ(in_place.cols(), 1000);
    rows = packed.leftCols(1000);
    EXPECT_EQ(0, std::memcmp(rows.data(), in_place.data(), sizeof(Scalar) * in_place.size()));
  }
}

TEST_F(EachKernel, TheBestBuiltInKernelIsActiveAndTakesThePapersShapes) {
  const auto kernels = AvailableGemmKernels();
  ASSERT_FALSE(kernels.empty());
  EXPECT_EQ(GemmKernel::kEigen, kernels.front());
  EXPECT_EQ(kernels.back(), ActiveGemmKernel());
#if !defined(COPYCAT_NN_DOUBLE) && defined(__AVX512F__)
  EXPECT_EQ(GemmKernel::kAvx512, ActiveGemmKernel());
#elif !defined(COPYCAT_NN_DOUBLE) && defined(__AVX2__) && defined(__FMA__)
  EXPECT_EQ(GemmKernel::kAvx2, ActiveGemmKernel());
#endif
  const bool own = ActiveGemmKernel() != GemmKernel::kEigen;
  EXPECT_EQ(own, UsesOwnKernel(300, 64, 300));  // E forward, batch 64
  EXPECT_EQ(own, UsesOwnKernel(300, 300, 64));  // E weight gradient
  EXPECT_EQ(own, UsesOwnKernel(64, 300, 300));  // E input gradient (transposed)
  EXPECT_FALSE(UsesOwnKernel(3, 64, 300));      // a 3-action output layer: Eigen
  EXPECT_FALSE(UsesOwnKernel(300, 1, 300));     // batch-1 inference: Eigen's matrix-vector product
  SetGemmKernel(GemmKernel::kEigen);
  EXPECT_FALSE(UsesOwnKernel(300, 64, 300));
}

// The GRU's hidden-to-hidden products run on the kernel (BC-OH RNN): its output, input
// gradient and parameter gradients under every kernel match Eigen's to rounding, over three
// steps (the first, from the zero state, skips them).
TEST_F(EachKernel, TheGruMatchesEigensProductsUnderEveryKernel) {
  LayerSpec spec;
  spec.type = LayerType::kGru;
  spec.out = 48;
  spec.steps = 3;
  const Mat x = RandomMat(30, 20, 21), dy = RandomMat(48, 20, 22);
  auto run = [&](GemmKernel kernel) {
    SetGemmKernel(kernel);
    Rng rng(5);
    auto gru = MakeLayer(spec, 30, rng);
    std::vector<Mat> out = {gru->Forward(x, Mode::kTrain), gru->Backward(dy, true, true)};
    std::vector<Param> params;
    gru->CollectParams("", &params);
    for (const Param& p : params) out.push_back(*p.grad);
    return out;
  };
  const std::vector<Mat> eigen = run(GemmKernel::kEigen);
  SetGemmKernel(AvailableGemmKernels().back());
  EXPECT_TRUE(UsesOwnKernel(3 * 48, 20, 48) || AvailableGemmKernels().size() == 1);
  for (GemmKernel kernel : AvailableGemmKernels()) {
    SCOPED_TRACE(Name(kernel));
    const std::vector<Mat> got = run(kernel);
    ASSERT_EQ(got.size(), eigen.size());
    for (size_t i = 0; i < got.size(); ++i) {
      ASSERT_EQ(got[i].rows(), eigen[i].rows());
      ASSERT_EQ(got[i].cols(), eigen[i].cols());
      EXPECT_GT(eigen[i].norm(), 0) << "output " << i;
      EXPECT_LT((got[i] - eigen[i]).norm(), 1e-5 * eigen[i].norm()) << "output " << i;
    }
  }
}

TEST_F(EachKernel, AKernelNotBuiltInIsRefusedByName) {
  const auto kernels = AvailableGemmKernels();
  for (GemmKernel kernel : {GemmKernel::kAvx2, GemmKernel::kAvx512}) {
    if (std::find(kernels.begin(), kernels.end(), kernel) != kernels.end()) continue;
    try {
      SetGemmKernel(kernel);
      ADD_FAILURE() << Name(kernel) << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(Name(kernel)), std::string::npos) << e.what();
    }
    EXPECT_EQ(kernels.back(), ActiveGemmKernel());
  }
}

TEST(Gemm, IsDeterministic) {
  const Mat a = RandomMat(300, 300, 7), b = RandomMat(300, 64, 8);
  Mat c1, c2;
  MatMul(a, b, &c1);
  MatMul(a, b, &c2);
  EXPECT_EQ(0, std::memcmp(c1.data(), c2.data(), sizeof(Scalar) * c1.size()));
}

// FillNormal (nn/random.h): the moments and tails of a standard normal, deterministic per
// seed, every element written for odd sizes too.
TEST(FillNormal, IsAStandardNormal) {
  Rng rng(11);
  Mat x(1001, 999);  // odd size: the last pair is half used
  x.setConstant(std::nanf(""));
  FillNormal(rng, &x);
  const double n = static_cast<double>(x.size());
  double sum = 0, sq = 0, quad = 0, beyond2 = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double v = x.data()[i];
    ASSERT_TRUE(std::isfinite(v)) << i;
    sum += v;
    sq += v * v;
    quad += v * v * v * v;
    beyond2 += std::abs(v) > 2 ? 1 : 0;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.005);
  EXPECT_NEAR(sq / n, 1.0, 0.005);
  EXPECT_NEAR(quad / n, 3.0, 0.03);
  EXPECT_NEAR(beyond2 / n, 0.0455, 0.001);  // P(|z| > 2)
  Rng again(11);
  Mat y(1001, 999);
  FillNormal(again, &y);
  EXPECT_EQ(0, std::memcmp(x.data(), y.data(), sizeof(Scalar) * x.size()));
}

}  // namespace
}  // namespace copycat::nn

namespace copycat::nn {
namespace {

// x rounded to bf16, round to nearest even (finite x), as a float.
float RoundBf16(float x) {
  uint32_t u;
  std::memcpy(&u, &x, sizeof(u));
  u += 0x7FFFu + ((u >> 16) & 1u);
  u &= 0xFFFF0000u;
  float r;
  std::memcpy(&r, &u, sizeof(r));
  return r;
}

MatD RoundedD(const Mat& m) { return m.unaryExpr(&RoundBf16).cast<double>(); }

// The bf16 contract (nn/gemm.h): C is the product of the bf16-rounded operands to fp32
// rounding (the same bound as the fp32 kernels' test), and so within bf16's rounding of the
// exact product: |C - A B| <= 2^-7 sum_k |A_ik| |B_kj| plus that.
void ExpectBf16Product(const Mat& got, const MatD& rounded, const MatD& exact, const MatD& magnitude,
                       Eigen::Index inner, const std::string& what) {
  ExpectNear(got, rounded, inner, what + " (vs the rounded operands)");
  for (Eigen::Index j = 0; j < exact.cols(); ++j) {
    for (Eigen::Index i = 0; i < exact.rows(); ++i) {
      ASSERT_NEAR(got(i, j), exact(i, j), 0x1p-7 * magnitude(i, j) + 1e-5 * (1 + std::abs(exact(i, j))))
          << what << " (vs the exact product) at (" << i << ", " << j << ")";
    }
  }
}

// The 8 x 8-tile transpose, tiles in pairs: every edge (rows and columns below, at and past
// multiples of 8 and 16) is Eigen's transpose exactly.
TEST(Transpose, EveryShapeIsExact) {
  for (int r : {1, 7, 8, 9, 16, 17, 24, 64, 300}) {
    for (int c : {1, 7, 8, 15, 16, 17, 24, 33, 64, 300}) {
      const Mat a = RandomMat(r, c, 9);
      Mat t(2, 2);
      Transpose(a, &t);
      ASSERT_EQ(t.rows(), c);
      ASSERT_EQ(t.cols(), r);
      const Mat want = a.transpose();
      EXPECT_EQ(0, std::memcmp(t.data(), want.data(), sizeof(Scalar) * want.size())) << r << " x " << c;
    }
  }
}

TEST(Bf16, EveryShapeIsTheProductOfTheRoundedOperands) {
  if (!Bf16Available()) GTEST_SKIP() << "this CPU has no AVX512_BF16 (or the build no AVX-512)";
  const ScopedPrecision bf16(Precision::kBf16);
  EXPECT_EQ(Precision::kBf16, ThreadPrecision());
  for (int m : {3, 16, 17, 47, 48, 64, 100, 300}) {
    for (int n : {1, 5, 8, 9, 64, 65}) {
      for (int k : {1, 7, 8, 9, 64, 103, 300}) {
        const std::string shape =
            std::to_string(m) + "x" + std::to_string(n) + " (inner " + std::to_string(k) + ")";
        const Mat a = RandomMat(m, k, 1), b = RandomMat(k, n, 2), bt = RandomMat(n, k, 3),
                  at = RandomMat(k, m, 5);
        const Mat bias = RandomMat(m, 1, 6);
        const MatD ad = a.cast<double>(), bd = b.cast<double>(), btd = bt.cast<double>(),
                   atd = at.cast<double>();
        const MatD mag = ad.cwiseAbs() * bd.cwiseAbs();
        Mat c, again;
        MatMul(a, b, &c);
        ExpectBf16Product(c, RoundedD(a) * RoundedD(b), ad * bd, mag, k, "A B " + shape);
        MatMul(a, b, &again);
        EXPECT_EQ(0, std::memcmp(c.data(), again.data(), sizeof(Scalar) * c.size())) << "A B twice " << shape;
        MatMul(a, b, &c, &bias);
        MatD with_bias = RoundedD(a) * RoundedD(b);
        with_bias.colwise() += bias.cast<double>().col(0);
        ExpectNear(c, with_bias, k, "A B + bias " + shape);
        MatMulTransB(a, bt, &c);
        ExpectBf16Product(c, RoundedD(a) * RoundedD(bt).transpose(), ad * btd.transpose(),
                          ad.cwiseAbs() * btd.cwiseAbs().transpose(), k, "A B^T " + shape);
        TransAScratch scratch;
        MatMulTransA(at, b, &c, &scratch);
        ExpectBf16Product(c, RoundedD(at).transpose() * RoundedD(b), atd.transpose() * bd,
                          atd.cwiseAbs().transpose() * bd.cwiseAbs(), k, "A^T B " + shape);
        if (HasFatalFailure()) return;
      }
    }
  }
}

TEST(Bf16, TheScopeRestoresFp32AndAMachineWithoutItIsTold) {
  EXPECT_EQ(Precision::kFp32, ThreadPrecision());
  if (Bf16Available()) {
    {
      const ScopedPrecision bf16(Precision::kBf16);
      EXPECT_EQ(Precision::kBf16, ThreadPrecision());
    }
    EXPECT_EQ(Precision::kFp32, ThreadPrecision());
    // Outside the scope the same product is fp32 again: the bits of the fp32 kernel.
    const Mat a = RandomMat(300, 300, 1), b = RandomMat(300, 64, 2);
    Mat fp32, bf16, back;
    MatMul(a, b, &fp32);
    {
      const ScopedPrecision scope(Precision::kBf16);
      MatMul(a, b, &bf16);
    }
    MatMul(a, b, &back);
    EXPECT_EQ(0, std::memcmp(fp32.data(), back.data(), sizeof(Scalar) * fp32.size()));
    EXPECT_GT((fp32 - bf16).norm(), 0);
    EXPECT_LT((fp32 - bf16).norm(), 1e-2 * fp32.norm());
  } else {
    try {
      const ScopedPrecision bf16(Precision::kBf16);
      ADD_FAILURE() << "bf16 accepted without AVX512_BF16";
    } catch (const FailedPrecondition& e) {
      EXPECT_NE(std::string(e.what()).find("use fp32"), std::string::npos) << e.what();
    }
    EXPECT_EQ(Precision::kFp32, ThreadPrecision());
  }
  SetBf16Enabled(false);  // as on a CPU without it
  EXPECT_FALSE(Bf16Available());
  EXPECT_THROW(ScopedPrecision(Precision::kBf16), FailedPrecondition);
  SetBf16Enabled(true);
  EXPECT_EQ(Precision::kFp32, ThreadPrecision());
}

}  // namespace
}  // namespace copycat::nn

namespace copycat::nn {
namespace {

// Mlp::KeepInputProductsFp32: under bf16 the layer that reads the input (after a Dropout) keeps
// the fp32 bits, and the layers after it do not.
TEST(Bf16, TheInputLayerOfANetworkCanKeepFp32) {
  if (!Bf16Available()) GTEST_SKIP() << "this CPU has no AVX512_BF16";
  LayerSpec drop;
  drop.type = LayerType::kDropout;
  drop.p = 0;
  const std::vector<LayerSpec> specs = {drop, LayerSpec{LayerType::kLinear, 64},
                                        LayerSpec{LayerType::kLinear, 48}};
  Rng r1(2), r2(2);
  Mlp fp32(specs, 40, r1), mixed(specs, 40, r2);
  mixed.KeepInputProductsFp32();
  const Mat x = RandomMat(40, 32, 8);
  const Mat first32 = (fp32.Forward(x, Mode::kTrain), fp32.layer(1).Forward(x, Mode::kTrain));
  const Mat out32 = fp32.Forward(x, Mode::kTrain);
  const ScopedPrecision bf16(Precision::kBf16);
  const Mat out = mixed.Forward(x, Mode::kTrain);
  const Mat first = mixed.layer(1).Forward(x, Mode::kTrain);
  EXPECT_EQ(0, std::memcmp(first.data(), first32.data(), sizeof(Scalar) * first.size()));
  EXPECT_GT((out - out32).norm(), 0);
  EXPECT_LT((out - out32).norm(), 1e-2 * out32.norm());
}

}  // namespace
}  // namespace copycat::nn

namespace copycat::nn {
namespace {

// Bf16Weights: the products with a weight's bf16 copies give the bits of the products that
// round and pack the weight themselves, for every panel height, column tail and odd size.
TEST(Bf16, WeightCopiesGiveTheBitsOfPackingInEachProduct) {
  if (!Bf16Available()) GTEST_SKIP() << "this CPU has no AVX512_BF16";
  const ScopedPrecision bf16(Precision::kBf16);
  for (const auto& [rows, cols] : std::vector<std::pair<int, int>>{
           {16, 8}, {17, 9}, {48, 47}, {64, 64}, {100, 103}, {128, 33}, {300, 300}, {200, 300}}) {
    for (int n : {8, 64, 65}) {
      const std::string what =
          std::to_string(rows) + "x" + std::to_string(cols) + ", batch " + std::to_string(n);
      const Mat w = RandomMat(rows, cols, 11), x = RandomMat(cols, n, 12), dy = RandomMat(rows, n, 13);
      const Mat bias = RandomMat(rows, 1, 14);
      Bf16Weights copies;
      copies.Rebuild(w);
      ASSERT_TRUE(copies.fresh());
      Mat packed, copied;
      MatMul(w, x, &packed, &bias);
      MatMul(w, x, &copied, &bias, &copies);
      EXPECT_EQ(0, std::memcmp(packed.data(), copied.data(), sizeof(Scalar) * packed.size()))
          << "W X " << what;
      TransAScratch s1, s2;
      MatMulTransA(w, dy, &packed, &s1);
      MatMulTransA(w, dy, &copied, &s2, &copies);
      EXPECT_EQ(0, std::memcmp(packed.data(), copied.data(), sizeof(Scalar) * packed.size()))
          << "W^T dY " << what;
      // Refreshed a block of columns at a time (as Adam does) after a change: the same again.
      Mat w2 = w * Scalar(0.5);
      w2(rows - 1, cols - 1) = Scalar(3);
      copies.MarkStale();
      for (Eigen::Index j = 0; j < cols; j += Bf16Weights::kRefreshColumns)
        copies.Refresh(w2, j, std::min<Eigen::Index>(cols, j + Bf16Weights::kRefreshColumns));
      copies.MarkFresh();
      MatMul(w2, x, &packed);
      MatMul(w2, x, &copied, nullptr, &copies);
      EXPECT_EQ(0, std::memcmp(packed.data(), copied.data(), sizeof(Scalar) * packed.size()))
          << "W2 X " << what;
      MatMulTransA(w2, dy, &packed, &s1);
      MatMulTransA(w2, dy, &copied, &s2, &copies);
      EXPECT_EQ(0, std::memcmp(packed.data(), copied.data(), sizeof(Scalar) * packed.size()))
          << "W2^T dY " << what;
      copies.MarkStale();
      EXPECT_THROW(MatMul(w2, x, &copied, nullptr, &copies), FailedPrecondition) << what;
    }
  }
}

// Adam writes the copies of the weights it updates; CollectParams (checkpoints, flat vectors)
// marks them stale. Training with them gives the bits of training where every product packs
// its weight itself (the copies made stale before each step), and a checkpoint loaded over
// fresh copies is what the next product uses.
TEST(Bf16, AdamsWeightCopiesKeepTheBitsOfTrainingAndCheckpointsReplaceThem) {
  if (!Bf16Available()) GTEST_SKIP() << "this CPU has no AVX512_BF16";
  const std::vector<LayerSpec> specs = PlainSpecs({70, 50}, 33, LayerType::kLeakyReLU);
  Rng r1(4), r2(4);
  Mlp kept(specs, 37, r1), repacked(specs, 37, r2);
  Adam adam_kept(kept.Params(), AdamOptions{}), adam_repacked(repacked.Params(), AdamOptions{});
  const Mat x = RandomMat(37, 64, 15), target = RandomMat(33, 64, 16);
  const ScopedPrecision bf16(Precision::kBf16);
  for (int step = 0; step < 6; ++step) {
    for (auto [net, adam, stale] :
         {std::tuple{&kept, &adam_kept, false}, {&repacked, &adam_repacked, true}}) {
      if (stale) net->Params();  // hands the weights out: their copies are rebuilt in the products
      const Mat dy = net->Forward(x, Mode::kTrain) - target;
      net->Backward(dy, false, true);
      adam->Step();
    }
  }
  Vec a, b;
  FlattenValues(kept.Params(), &a);
  FlattenValues(repacked.Params(), &b);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), sizeof(Scalar) * a.size()));
  Rng r3(9);
  Mlp other(specs, 37, r3);
  const Mat before = other.Forward(x, Mode::kEval);  // its copies are fresh now
  Checkpoint c;
  c.AddAll(kept.Params());
  c.LoadInto(other.Params());
  const Mat want = kept.Forward(x, Mode::kEval), got = other.Forward(x, Mode::kEval);
  EXPECT_GT((got - before).norm(), 0);
  EXPECT_EQ(0, std::memcmp(want.data(), got.data(), sizeof(Scalar) * want.size()));
}

}  // namespace
}  // namespace copycat::nn
