#include "copycat/common/table.h"

#include <gtest/gtest.h>

#include <sstream>

namespace copycat {
namespace {

// Every line of a markdown table has its column bars at the same character positions.
std::vector<std::vector<size_t>> BarPositions(const std::string& markdown) {
  std::vector<std::vector<size_t>> out;
  std::istringstream in(markdown);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<size_t> bars;
    size_t chars = 0;
    for (char ch : line) {
      if ((static_cast<unsigned char>(ch) & 0xC0) == 0x80) continue;
      if (ch == '|') bars.push_back(chars);
      ++chars;
    }
    out.push_back(bars);
  }
  return out;
}

TEST(Table, ColumnsLineUpWithMultiByteCharacters) {
  Table t({"method", "hopper"});
  t.AddRow({"bc_oh", "315 ± 122 [293 ± 83]"});
  t.AddRow({"expert (TRPO)", "1760"});
  t.AddRow({"fca"});  // a short row is padded with empty cells
  const std::string md = t.ToMarkdown();
  const auto bars = BarPositions(md);
  ASSERT_EQ(bars.size(), 5u);
  for (const auto& b : bars) EXPECT_EQ(b, bars[0]) << md;
  // "315 ± 122 [293 ± 83]" is 20 characters: the widest cell sets the column.
  EXPECT_EQ(bars[0], (std::vector<size_t>{0, 16, 39})) << md;
  EXPECT_NE(md.find("| bc_oh         | 315 ± 122 [293 ± 83] |"), std::string::npos) << md;
  EXPECT_NE(md.find("| fca           |                      |"), std::string::npos) << md;
}

}  // namespace
}  // namespace copycat
