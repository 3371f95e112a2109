// Atomic file writes and output checks: a failed write names the file and the system's reason,
// leaves the old file as it was and no temporary file behind.
#include "copycat/common/paths.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "copycat/common/check.h"

namespace copycat {
namespace {

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A file-size limit makes the write fail with EFBIG (as a full disk fails with ENOSPC).
TEST(Paths, AFailedAtomicWriteNamesTheReasonAndLeavesNoTemporaryFile) {
  namespace fs = std::filesystem;
  const std::string dir = ::testing::TempDir() + "/copycat_paths_" + std::to_string(::getpid());
  fs::create_directories(dir);
  const std::string path = dir + "/p.state.ckpt";
  WriteFileAtomic(path, "old contents", "training state");
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string message;
  try {
    WriteFileAtomic(path, std::string(100000, 'x'), "training state");
  } catch (const InvalidArgument& e) {
    message = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_NE(message.find("training state '" + path + "': write failed (File too large)"), std::string::npos)
      << message;
  EXPECT_NE(message.find("the temporary file was removed"), std::string::npos) << message;
  EXPECT_EQ(Read(path), "old contents");
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(entry.path().string(), path) << "left behind";
  }
  EXPECT_EQ(files, 1);
  fs::remove_all(dir);
}

TEST(Paths, AnOutputThatCannotBeWrittenIsRefusedUpFront) {
  const std::string dir = ::testing::TempDir();
  try {
    CheckWritableFile(dir, "copycat record: --out");
    ADD_FAILURE() << "a directory was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("copycat record: --out '" + dir +
                                         "' is a directory; expected a file name"),
              std::string::npos)
        << e.what();
  }
  try {
    CheckWritableFile("/nonexistent_dir_for_copycat/x.bag", "copycat record: --out");
    ADD_FAILURE() << "a missing directory was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("cannot be written (No such file or directory)"), std::string::npos)
        << e.what();
  }
  CheckWritableFile(dir + "/copycat_ok.bag", "out");
  EXPECT_FALSE(FileExists(dir + "/copycat_ok.bag"));
  EXPECT_FALSE(FileExists(dir + "/copycat_ok.bag.write-check"));
}

}  // namespace
}  // namespace copycat
