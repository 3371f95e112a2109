#include "cli_args.h"

#include <iostream>
#include <sstream>

#include "copycat/common/check.h"

namespace copycat::cli {

Args::Args(std::string command, std::string summary, std::vector<Spec> specs)
    : command_(std::move(command)), summary_(std::move(summary)), specs_(std::move(specs)) {}

const Args::Spec& Args::Find(const std::string& name) const {
  for (const auto& s : specs_) {
    if (s.name == name) return s;
  }
  std::string known;
  for (const auto& s : specs_) known += (known.empty() ? "--" : ", --") + s.name;
  throw InvalidArgument(StrCat("copycat ", command_, ": unknown option '--", name,
                               "'; expected one of: ", known.empty() ? "(none)" : known, " (see --help)"));
}

bool Args::ParseOrPrintHelp(const std::vector<std::string>& argv) {
  Parse(argv);
  if (help_) std::cout << Usage();
  return !help_;
}

void Args::Parse(const std::vector<std::string>& argv) {
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a == "--help" || a == "-h") {
      help_ = true;
      continue;
    }
    if (a.rfind("--", 0) != 0) {
      positional_.push_back(a);
      continue;
    }
    std::string name = a.substr(2), value;
    const auto eq = name.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const Spec& spec = Find(name);
    if (spec.takes_value && !inline_value) {
      COPYCAT_CHECK_ARG(i + 1 < argv.size(), "copycat ", command_, ": option --", name, " expects a value");
      value = argv[++i];
    } else if (!spec.takes_value) {
      COPYCAT_CHECK_ARG(!inline_value, "copycat ", command_, ": option --", name, " takes no value");
      value = "true";
    }
    values_[name] = value;
    all_values_[name].push_back(value);
  }
}

std::string Args::Get(const std::string& name) const {
  const auto it = values_.find(name);
  return it != values_.end() ? it->second : Find(name).default_value;
}

std::vector<std::string> Args::GetAll(const std::string& name) const {
  Find(name);
  const auto it = all_values_.find(name);
  return it != all_values_.end() ? it->second : std::vector<std::string>{};
}

long Args::GetInt(const std::string& name) const {
  // Options that count something (iterations, episodes, ...) must be >= 1 wherever they
  // appear: 0 or a negative count is never "use the default" silently.
  static const char* const kCounts[] = {"iterations", "episodes", "transitions", "threads", "jobs",
                                        "queries",    "steps",    "total-steps", "rounds"};
  const std::string v = Get(name);
  long x = 0;
  bool ok = false;
  try {
    size_t used = 0;
    x = std::stol(v, &used);
    ok = used == v.size();
  } catch (const std::exception&) {
  }
  if (!ok)
    throw InvalidArgument(StrCat("copycat ", command_, ": --", name, " is '", v, "'; expected an integer"));
  for (const char* c : kCounts) {
    if (name == c && x < 1) {
      throw InvalidArgument(
          StrCat("copycat ", command_, ": --", name, " is ", x, "; expected an integer >= 1"));
    }
  }
  return x;
}

double Args::GetDouble(const std::string& name) const {
  const std::string v = Get(name);
  try {
    size_t used = 0;
    const double x = std::stod(v, &used);
    if (used == v.size()) return x;
  } catch (const std::exception&) {
  }
  throw InvalidArgument(StrCat("copycat ", command_, ": --", name, " is '", v, "'; expected a number"));
}

std::string Args::Usage() const {
  std::ostringstream os;
  os << "usage: copycat " << command_ << " [options]\n\n" << summary_ << "\n\noptions:\n";
  for (const auto& s : specs_) {
    std::string left = "  --" + s.name + (s.takes_value ? " VALUE" : "");
    if (left.size() < 28) left.resize(28, ' ');
    os << left << " " << s.help;
    if (!s.default_value.empty()) os << " (default: " << s.default_value << ")";
    os << "\n";
  }
  os << "  --help                       show this help\n";
  return os.str();
}

}  // namespace copycat::cli
