// The progress line: a line per period off a terminal, a redraw in place on one, silence for
// a job that ends before its first line, and a rate that leaves out resumed work.
#include "copycat/common/progress.h"

#include <gtest/gtest.h>

#include <sstream>
#include <thread>

namespace copycat {
namespace {

TEST(Progress, LinesOffATerminalRedrawOnOne) {
  std::ostringstream log;
  {
    Progress p("record hopper", 100, "transitions", &log, false, 0.0);
    p.Set(25);
    p.Add(25);
  }
  const std::string text = log.str();
  EXPECT_NE(text.find("record hopper: 25/100 transitions (25%)"), std::string::npos) << text;
  EXPECT_NE(text.find("record hopper: 50/100 transitions (50%)"), std::string::npos) << text;
  EXPECT_NE(text.find(", ETA "), std::string::npos) << text;
  EXPECT_NE(text.find(", done in "), std::string::npos) << text;  // the destructor's last line
  EXPECT_EQ(text.find('\r'), std::string::npos);

  std::ostringstream tty;
  {
    Progress p("evaluate", 4, "episodes", &tty, true, 10.0);
    std::this_thread::sleep_for(std::chrono::milliseconds(250));  // past the terminal's 0.2 s
    p.Add(1);
    p.Finish();
    p.Finish();  // once only
  }
  EXPECT_EQ(tty.str().rfind("\r\033[K", 0), 0u) << tty.str();
  EXPECT_EQ(tty.str().back(), '\n');
  EXPECT_EQ(tty.str().find("1/4 episodes", 0) != std::string::npos, true) << tty.str();
}

TEST(Progress, AShortJobStaysSilentAndResumedWorkIsNotInTheRate) {
  std::ostringstream quiet;
  {
    Progress p("train", 10, "iterations", &quiet, false, 10.0);
    p.Set(10);
  }
  EXPECT_TRUE(quiet.str().empty()) << quiet.str();
  std::ostringstream log;
  Progress p("train", 1000, "iterations", &log, false, 0.0);
  p.Resume(900);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  p.Set(910);
  // 10 iterations in >= 0.1 s: at most 100/s, not the 9,100/s counting the resumed 900.
  const std::string text = log.str();
  const auto at = text.find("(91%), ");
  ASSERT_NE(at, std::string::npos) << text;
  EXPECT_LE(std::stod(text.substr(at + 7)), 100.0) << text;
}

}  // namespace
}  // namespace copycat
