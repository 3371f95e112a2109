// Plain-text and markdown tables for reports and command output.
#pragma once

#include <string>
#include <vector>

namespace copycat {

class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  void AddRow(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  // GitHub-flavoured markdown with padded columns (readable as plain text too).
  std::string ToMarkdown() const;
  size_t num_rows() const { return rows_.size(); }

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

// printf-style formatting into a std::string.
std::string Format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

}  // namespace copycat
