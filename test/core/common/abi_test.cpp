// A translation unit built for x86-64's default ISA (no AVX; see abi_tests in CMakeLists.txt),
// as a package that links copycat_core without -march=native is: Eigen objects made on one
// side of the library boundary and freed or resized on the other must survive, and both sides
// must agree on Eigen's alignment (cmake/copycat_imitation-extras.cmake).
#include "copycat/common/abi.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdint>

#include "copycat/common/rng.h"
#include "copycat/il/ccil.h"
#include "copycat/rl/trpo_math.h"

namespace copycat {
namespace {

bool Aligned(const void* p, int bytes) { return reinterpret_cast<std::uintptr_t>(p) % bytes == 0; }

TEST(Abi, ThisTranslationUnitIsBuiltWithoutAvx) {
#ifdef __AVX__
  GTEST_SKIP() << "built with AVX: the test would not cross an ISA boundary";
#endif
  SUCCEED();
}

TEST(Abi, EigenSettingsAgreeWithTheLibrary) {
  EXPECT_EQ(LibraryEigenMaxAlignBytes(), EIGEN_MAX_ALIGN_BYTES);
  EXPECT_EQ(EIGEN_MAX_ALIGN_BYTES, 64);
  EXPECT_EQ(LibraryEigenStackAllocationLimit(), EIGEN_STACK_ALLOCATION_LIMIT);
  EXPECT_EQ(EIGEN_STACK_ALLOCATION_LIMIT, 1048576);
}

TEST(Abi, MatricesCrossTheLibraryBoundaryBothWays) {
  Rng rng(7);
  const Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(33, -2.0, 2.0);
  for (int round = 0; round < 50; ++round) {
    // Allocated by the library, freed here.
    const Eigen::VectorXd mask = il::SampleMask(w, 0.5, rng);
    ASSERT_EQ(mask.size(), w.size());
    EXPECT_TRUE(Aligned(mask.data(), EIGEN_MAX_ALIGN_BYTES));
    EXPECT_TRUE(((mask.array() == 0.0) || (mask.array() == 1.0)).all());
  }
  // Allocated here (the wrong size), freed and reallocated by the library.
  Eigen::MatrixXd x(40, 3);
  Eigen::VectorXd y(40);
  for (int i = 0; i < 40; ++i) {
    x.row(i) << i, (i * 7) % 5, (i * 3) % 11;
    y(i) = 2.0 * x(i, 0) - x(i, 1) + 0.5 * x(i, 2) + 3.0;
  }
  Eigen::VectorXd fitted = Eigen::VectorXd::Constant(100, 9.0);
  double b = 0;
  il::RidgeFit(x, y, 1e-9, &fitted, &b);
  ASSERT_EQ(fitted.size(), 3);
  EXPECT_NEAR(fitted(0), 2.0, 1e-6);
  EXPECT_NEAR(fitted(1), -1.0, 1e-6);
  EXPECT_NEAR(fitted(2), 0.5, 1e-6);
  EXPECT_NEAR(b, 3.0, 1e-5);
  // Made here inside the callback, consumed and freed by the library.
  const Eigen::Vector3d diag(4.0, 2.0, 1.0);
  const Eigen::VectorXd rhs = Eigen::Vector3d(4.0, 1.0, -2.0);
  const Eigen::VectorXd sol = rl::ConjugateGradient(
      [&](const Eigen::VectorXd& v) { return Eigen::VectorXd(diag.cwiseProduct(v)); }, rhs, 10);
  EXPECT_NEAR(sol(0), 1.0, 1e-9);
  EXPECT_NEAR(sol(1), 0.5, 1e-9);
  EXPECT_NEAR(sol(2), -2.0, 1e-9);
}

}  // namespace
}  // namespace copycat
