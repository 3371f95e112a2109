// robomimic's HDF5 layout (copycat/hdf5/robomimic.h): a round trip keeps every number bit for
// bit, h5py reads the export the way robomimic's SequenceDataset indexes it, and bad files are
// refused naming the demo and the key.
#include "copycat/hdf5/robomimic.h"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <string>

#include "copycat/common/check.h"
#include "copycat/common/rng.h"

namespace copycat::hdf5 {
namespace {

std::string Temp(const std::string& name) {
  return ::testing::TempDir() + "/robomimic_" + std::to_string(::getpid()) + "_" + name;
}

// Episodes of `env` with random values, some of them extreme (every bit must survive).
data::DemoSet Random(const sim::EnvOptions& env, int episodes, bool rewards) {
  const sim::Env probe(env);
  data::DemoSet s;
  s.env = probe.options();
  s.rewards_known = rewards;
  Rng rng(3);
  for (int e = 0; e < episodes; ++e) {
    data::Episode ep;
    const int T = 5 + 7 * e;
    ep.positions.resize(probe.obs_dim(sim::ObsMode::kPositions), T);
    ep.full.resize(probe.obs_dim(sim::ObsMode::kFull), T);
    ep.actions.resize(probe.action_dim(), T);
    ep.rewards.resize(T);
    for (auto* m : {&ep.positions, &ep.full, &ep.actions}) {
      for (Eigen::Index i = 0; i < m->size(); ++i)
        m->data()[i] = rng.Normal() * std::pow(10.0, rng.Uniform(-300, 300));
    }
    for (int t = 0; t < T; ++t) ep.rewards[t] = rewards ? rng.Normal() : 0.0;
    ep.positions(0, 0) = std::numeric_limits<double>::denorm_min();
    ep.terminated = e % 2 == 1;
    s.episodes.push_back(ep);
  }
  return s;
}

void ExpectSame(const data::DemoSet& a, const data::DemoSet& b) {
  ASSERT_EQ(a.episodes.size(), b.episodes.size());
  for (size_t e = 0; e < a.episodes.size(); ++e) {
    const auto& x = a.episodes[e];
    const auto& y = b.episodes[e];
    ASSERT_EQ(x.length(), y.length()) << e;
    EXPECT_EQ(0, std::memcmp(x.positions.data(), y.positions.data(), sizeof(double) * x.positions.size()))
        << e;
    EXPECT_EQ(0, std::memcmp(x.full.data(), y.full.data(), sizeof(double) * x.full.size())) << e;
    EXPECT_EQ(0, std::memcmp(x.actions.data(), y.actions.data(), sizeof(double) * x.actions.size())) << e;
    EXPECT_EQ(0, std::memcmp(x.rewards.data(), y.rewards.data(), sizeof(double) * x.rewards.size())) << e;
    EXPECT_EQ(x.terminated, y.terminated) << e;
  }
}

std::string RobotWithVelocities() {
  const std::string path = Temp("arm_velocities.yaml");
  std::ofstream(path) << "robot:\n  name: arm_velocities\n  model: " << COPYCAT_SOURCE_DIR
                      << "/test/data/robots/three_link_arm.xml\n  control_period_s: 0.01\n"
                         "  observe: [shoulder, elbow, wrist]\n  observe_velocities: [shoulder, elbow]\n"
                         "  command:\n    - {actuator: shoulder_motor, kind: effort, low: -1, high: 1}\n"
                         "    - {actuator: elbow_motor, kind: effort, low: -1, high: 1}\n";
  return path;
}

std::string Error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "no error";
}

TEST(Robomimic, ARoundTripKeepsEveryNumberBitForBit) {
  sim::EnvOptions hopper;
  const data::DemoSet s = Random(hopper, 3, /*rewards=*/true);
  const std::string path = Temp("hopper.hdf5");
  WriteRobomimic(s, path);
  const data::DemoSet back = ReadRobomimic(path, hopper, {});
  ExpectSame(s, back);
  EXPECT_TRUE(back.rewards_known);
  EXPECT_EQ(back.env.robot, "hopper");
  std::remove(path.c_str());
}

TEST(Robomimic, ARobotFileGetsOneObsKeyPerJointGroupAndNoRewardsWhereUnknown) {
  sim::EnvOptions arm;
  arm.robot_file = RobotWithVelocities();
  const std::vector<ObsKey> keys = ObsKeysOf(arm);
  ASSERT_EQ(keys.size(), 2u);
  EXPECT_EQ(keys[0].name, "joint_positions");
  EXPECT_EQ(keys[0].dim, 3);
  EXPECT_EQ(keys[1].name, "joint_velocities");
  EXPECT_EQ(keys[1].dim, 2);
  const data::DemoSet s = Random(arm, 2, /*rewards=*/false);
  const std::string path = Temp("arm.hdf5");
  WriteRobomimic(s, path);
  const data::DemoSet back = ReadRobomimic(path, arm, {"joint_positions", "joint_velocities"});
  ExpectSame(s, back);
  EXPECT_FALSE(back.rewards_known);
  // The keys are chosen by name: in another order, or only some of them, they do not give
  // the robot's observation as the policy sees it.
  EXPECT_NE(Error([&] {
              ReadRobomimic(path, arm, {"joint_positions"});
            }).find("the obs keys give 3 values per sample; 'arm_velocities' observes 5"),
            std::string::npos);
  // h5py reads it with robomimic's layout.
  const std::string cmd =
      StrCat("/usr/bin/python3 ", COPYCAT_SOURCE_DIR, "/test/core/hdf5/robomimic_layout.py ", path,
             " joint_positions,joint_velocities 2 > ", path, ".out 2>&1");
  const int rc = std::system(cmd.c_str());
  std::ifstream in(path + ".out");
  const std::string out((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("ok 2 demos"), std::string::npos) << out;
  std::remove((path + ".out").c_str());
  std::remove(path.c_str());
}

// Opens `path` for writing and runs `edit` on its data/demo_0 group.
void Edit(const std::string& path, const std::function<void(hid_t demo)>& edit) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t d = H5Gopen2(f, "data/demo_0", H5P_DEFAULT);
  ASSERT_GE(d, 0);
  edit(d);
  H5Gclose(d);
  H5Fclose(f);
}

void Replace(hid_t demo, const char* name, hsize_t rows, hsize_t cols, const std::vector<double>& v,
             bool chunked_unwritten = false) {
  H5Ldelete(demo, name, H5P_DEFAULT);
  const hsize_t dims[2] = {rows, cols};
  const hid_t space = H5Screate_simple(2, dims, nullptr);
  const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
  if (chunked_unwritten) {
    const hsize_t chunk[2] = {1024, cols};
    H5Pset_chunk(plist, 2, chunk);
  }
  const hid_t ds = H5Dcreate2(demo, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, plist, H5P_DEFAULT);
  if (!chunked_unwritten) H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(ds);
  H5Pclose(plist);
  H5Sclose(space);
}

TEST(Robomimic, BadFilesAreRefusedNamingTheDemoAndTheKey) {
  sim::EnvOptions hopper;
  const data::DemoSet s = Random(hopper, 2, true);
  const std::string good = Temp("good.hdf5");
  WriteRobomimic(s, good);
  const int n = s.episodes[0].length();
  const auto fresh = [&](const std::string& name) {
    const std::string p = Temp(name);
    std::ifstream src(good, std::ios::binary);
    std::ofstream(p, std::ios::binary) << src.rdbuf();
    return p;
  };
  // A missing obs key, listing the ones there are.
  EXPECT_NE(Error([&] {
              ReadRobomimic(good, hopper, {"joint_pos"});
            }).find("data/demo_0/obs/joint_pos is missing; data/demo_0/obs has: joint_positions"),
            std::string::npos);
  // Ragged lengths.
  std::string p = fresh("ragged.hdf5");
  Edit(p,
       [&](hid_t d) { Replace(d, "obs/joint_positions", n - 1, 5, std::vector<double>(5 * (n - 1), 0.0)); });
  EXPECT_NE(Error([&] {
              ReadRobomimic(p, hopper, {});
            }).find("data/demo_0/obs/joint_positions has 4 samples, the demo's actions 5 (ragged lengths)"),
            std::string::npos)
      << Error([&] { ReadRobomimic(p, hopper, {}); });
  // A NaN, with its sample.
  p = fresh("nan.hdf5");
  Edit(p, [&](hid_t d) {
    std::vector<double> a(3 * n, 0.5);
    a[3 * 2 + 1] = std::nan("");
    Replace(d, "actions", n, 3, a);
  });
  EXPECT_NE(
      Error([&] { ReadRobomimic(p, hopper, {}); }).find("data/demo_0/actions holds nan at sample 2, value 1"),
      std::string::npos)
      << Error([&] { ReadRobomimic(p, hopper, {}); });
  // A width the robot does not take.
  p = fresh("width.hdf5");
  Edit(p, [&](hid_t d) { Replace(d, "actions", n, 4, std::vector<double>(4 * n, 0.0)); });
  EXPECT_NE(Error([&] {
              ReadRobomimic(p, hopper, {});
            }).find("data/demo_0/actions has 4 values per sample; 'hopper' takes 3"),
            std::string::npos);
  // A dataset that claims far more than the file holds: refused before anything is allocated.
  p = fresh("huge.hdf5");
  Edit(p, [&](hid_t d) { Replace(d, "actions", hsize_t{1} << 40, 3, {}, /*chunked_unwritten=*/true); });
  EXPECT_NE(Error([&] { ReadRobomimic(p, hopper, {}); }).find("claims 1099511627776 x 3 values"),
            std::string::npos)
      << Error([&] { ReadRobomimic(p, hopper, {}); });
  // Not HDF5 at all, and no file.
  p = Temp("not.hdf5");
  std::ofstream(p) << "robot: bag\n";
  EXPECT_NE(Error([&] { ReadRobomimic(p, hopper, {}); }).find("is not an HDF5 file"), std::string::npos);
  EXPECT_NE(Error([&] { ReadRobomimic(Temp("absent.hdf5"), hopper, {}); }).find("does not exist"),
            std::string::npos);
  for (const char* name : {"good.hdf5", "ragged.hdf5", "nan.hdf5", "width.hdf5", "huge.hdf5", "not.hdf5"}) {
    std::remove(Temp(name).c_str());
  }
}

}  // namespace
}  // namespace copycat::hdf5
