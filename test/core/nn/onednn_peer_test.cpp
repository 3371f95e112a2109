// bench/onednn_peer, the reference `copycat bench nn` measures its kernels against: it runs
// oneDNN's fast matmul (not its reference implementation, which would make any kernel look
// good), caps the ISA at AVX2 when asked, and refuses bad arguments by name.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "copycat/common/paths.h"

namespace {

using copycat::ExecutablePath;

std::string PeerPath() {
  const std::string self = ExecutablePath();  // the peer is built beside the tests
  return self.substr(0, self.rfind('/')) + "/onednn_peer";
}

// The peer's output (stdout and stderr) and exit status.
std::string RunPeer(const std::string& args, int* status) {
  FILE* p = popen(("env OMP_NUM_THREADS=1 " + PeerPath() + " " + args + " 2>&1").c_str(), "r");
  std::string text;
  char buf[512];
  while (p != nullptr && fgets(buf, sizeof(buf), p) != nullptr) text += buf;
  const int rc = p != nullptr ? pclose(p) : -1;
  *status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return text;
}

TEST(OneDnnPeer, RunsTheFastMatmulAndCapsTheIsa) {
  ASSERT_EQ(0, ::access(PeerPath().c_str(), X_OK)) << PeerPath() << " is not built";
  int status = 0;
  std::string out = RunPeer("--isa native --precision fp32 --seconds 0.05", &status);
  ASSERT_EQ(0, status) << out;
  EXPECT_NE(out.find("\"gflops\": "), std::string::npos) << out;
  EXPECT_GT(std::atof(out.c_str() + out.find("\"gflops\": ") + 10), 0.0) << out;
  EXPECT_EQ(out.find("ref:"), std::string::npos) << "oneDNN fell back to its reference matmul: " << out;
  out = RunPeer("--isa avx2 --precision fp32 --seconds 0.05", &status);
  ASSERT_EQ(0, status) << out;
  EXPECT_NE(out.find("\"isa\": \"avx2\""), std::string::npos) << out;
  EXPECT_EQ(out.find("ref:"), std::string::npos) << out;
}

TEST(OneDnnPeer, RefusesBadArgumentsByName) {
  int status = 0;
  std::string out = RunPeer("--isa sse9", &status);
  EXPECT_EQ(2, status);
  EXPECT_NE(out.find("--isa is 'sse9'; expected native or avx2"), std::string::npos) << out;
  out = RunPeer("--precision fp8", &status);
  EXPECT_EQ(2, status);
  EXPECT_NE(out.find("--precision is 'fp8'"), std::string::npos) << out;
  out = RunPeer("--isa avx2 --precision bf16", &status);
  EXPECT_EQ(2, status);
  EXPECT_NE(out.find("bf16 needs AVX512_BF16"), std::string::npos) << out;
  out = RunPeer("--frobnicate 1", &status);
  EXPECT_EQ(2, status);
  EXPECT_NE(out.find("unknown option --frobnicate"), std::string::npos) << out;
}

}  // namespace
