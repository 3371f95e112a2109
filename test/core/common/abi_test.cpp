// A translation unit built for x86-64's default ISA (no AVX; see abi_tests in CMakeLists.txt),
// as a package that links copycat_core without -march=native is: Eigen objects made on one
// side of the library boundary and freed or resized on the other must survive, and both sides
// must agree on Eigen's alignment (cmake/copycat_imitation-extras.cmake). The last test builds
// a real catkin package against the devel space, with CMake's default flags, and runs it.
#include "copycat/common/abi.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Core>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "copycat/common/rng.h"
#include "copycat/common/subprocess.h"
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

void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// What a lab's own package does: find_package(catkin COMPONENTS copycat_imitation), link
// ${catkin_LIBRARIES}, no -march. It gets the pinned settings from the package's CFG_EXTRAS.
TEST(Abi, ACatkinPackageBuiltWithDefaultFlagsUsesTheLibraries) {
  const std::string root = ::testing::TempDir() + "/abi_consumer_" + std::to_string(::getpid());
  const std::string src = root + "/src", build = root + "/build";
  ASSERT_EQ(RunProcess({"rm", "-rf", root}), 0);
  ASSERT_EQ(RunProcess({"mkdir", "-p", src, build}), 0);
  Write(src + "/package.xml",
        "<?xml version=\"1.0\"?>\n<package format=\"2\">\n  <name>abi_consumer</name>\n  "
        "<version>0.0.1</version>\n  <description>links copycat_imitation</description>\n  "
        "<maintainer email=\"dev@example.com\">dev</maintainer>\n  <license>MIT</license>\n  "
        "<buildtool_depend>catkin</buildtool_depend>\n  <depend>copycat_imitation</depend>\n</package>\n");
  Write(src + "/CMakeLists.txt",
        "cmake_minimum_required(VERSION 3.16)\nproject(abi_consumer CXX)\nset(CMAKE_CXX_STANDARD 17)\n"
        "find_package(catkin REQUIRED COMPONENTS copycat_imitation)\nfind_package(Eigen3 REQUIRED)\n"
        "catkin_package()\ninclude_directories(${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})\n"
        "add_executable(consumer main.cpp)\ntarget_link_libraries(consumer ${catkin_LIBRARIES})\n");
  Write(src + "/main.cpp",
        "#include <cstdio>\n#include \"copycat/common/abi.h\"\n#include \"copycat/common/rng.h\"\n"
        "#include \"copycat/il/ccil.h\"\nint main() {\n  copycat::Rng rng(1);\n"
        "  const Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(33, -2, 2);\n  double ones = 0;\n"
        "  for (int i = 0; i < 100; ++i) ones += copycat::il::SampleMask(w, 0.5, rng).sum();\n"
        "  std::printf(\"%d %d %ld %ld %.0f\\n\", EIGEN_MAX_ALIGN_BYTES, "
        "copycat::LibraryEigenMaxAlignBytes(),\n"
        "              static_cast<long>(EIGEN_STACK_ALLOCATION_LIMIT), "
        "copycat::LibraryEigenStackAllocationLimit(), ones);\n"
        "}\n");
  ASSERT_EQ(
      RunProcess({"cmake", "-S", src, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                  "-DCMAKE_PREFIX_PATH=" COPYCAT_DEVEL_PREFIX, "-DCATKIN_DEVEL_PREFIX=" + build + "/devel",
                  "-DPYTHON_EXECUTABLE=/usr/bin/python3", "-DPython3_EXECUTABLE=/usr/bin/python3"}),
      0);
  ASSERT_EQ(RunProcess({"cmake", "--build", build}), 0);
  std::string out;
  ASSERT_EQ(RunProcessCapture({build + "/devel/lib/abi_consumer/consumer"}, &out), 0) << out;
  std::istringstream in(out);
  int align = 0, library_align = 0;
  long limit = 0, library_limit = 0;
  double ones = -1;
  in >> align >> library_align >> limit >> library_limit >> ones;
  EXPECT_EQ(align, 64) << out;
  EXPECT_EQ(library_align, 64) << out;
  EXPECT_EQ(limit, 1048576) << out;
  EXPECT_EQ(library_limit, 1048576) << out;
  // 100 masks of 33 Bernoulli draws, each a 0 or a 1.
  EXPECT_GT(ones, 0) << out;
  EXPECT_LT(ones, 3300) << out;
  RunProcess({"rm", "-rf", root});
}

}  // namespace
}  // namespace copycat
