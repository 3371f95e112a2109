// Error helpers for core boundaries: every message names the item and what was expected.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace copycat {

// Thrown for bad user input: configs, files, sizes, values.
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Thrown when an operation is called in a state that does not allow it.
class FailedPrecondition : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace internal {
inline void AppendAll(std::ostringstream&) {}
template <typename T, typename... Rest>
void AppendAll(std::ostringstream& os, const T& first, const Rest&... rest) {
  os << first;
  AppendAll(os, rest...);
}
}  // namespace internal

// Concatenates its arguments with operator<<.
template <typename... Args>
std::string StrCat(const Args&... args) {
  std::ostringstream os;
  internal::AppendAll(os, args...);
  return os.str();
}

// The items with `sep` between them: the lists of names that messages give ("a, b, c").
inline std::string Join(const std::vector<std::string>& items, const std::string& sep = ", ") {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i ? sep : "") + items[i];
  return out;
}

}  // namespace copycat

// COPYCAT_CHECK_ARG(cond, parts...) throws copycat::InvalidArgument(StrCat(parts...)).
#define COPYCAT_CHECK_ARG(cond, ...)                                               \
  do {                                                                             \
    if (!(cond)) throw ::copycat::InvalidArgument(::copycat::StrCat(__VA_ARGS__)); \
  } while (0)
