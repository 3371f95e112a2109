#include "cli_args.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

#include "copycat/common/check.h"
#include "copycat/il/trainer.h"

namespace copycat::cli {

Args::Args(std::string command, std::string summary, std::vector<Spec> specs)
    : command_(std::move(command)), summary_(std::move(summary)), specs_(std::move(specs)) {}

namespace {
// The range of every integer option, in one place: counts are >= 1 wherever they appear (0 or
// a negative count is never "use the default" silently), and every value is bounded so that
// nothing derived from it (report intervals, kept checkpoints, buffers) can overflow.
struct Range {
  const char* name;
  long lo, hi;
};
constexpr long kBillion = 1000000000L;
constexpr Range kRanges[] = {
    {"iterations", 1, il::kMaxIterations},
    {"episodes", 1, 1000000},
    {"transitions", 1, kBillion},
    {"threads", 1, 1024},
    {"jobs", 1, 1024},
    {"queries", 1, kBillion},
    {"steps", 1, kBillion},
    {"total-steps", 1, 1000 * kBillion},
    {"rounds", 1, 10000},
    {"gym-steps", 0, 1000 * kBillion},  // 0: no gym-protocol curves (bench trpo)
    {"repeats", 1, 10000},
    {"frame-skip", 0, 10000},  // 0: the robot's own
    {"fps", 1, 1000},
    {"tile-width", 16, 8192},
    {"tile-height", 16, 8192},
    {"probe-epochs", 1, 1000000},
    {"history-ablation", 1, 100000},
    {"history", 1, 1000},
    {"max-parallel", 0, 1000000},  // 0: no limit
    {"cell", 0, kBillion},
    {"realtime-priority", 0, 99},
};
bool IsSeed(const std::string& name) {
  return name == "seed" || (name.size() > 5 && name.compare(name.size() - 5, 5, "-seed") == 0);
}
bool IsRanged(const std::string& name) {
  for (const Range& r : kRanges) {
    if (name == r.name) return true;
  }
  return IsSeed(name);
}
}  // namespace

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
  // Every count and seed given is checked here, before the command does any work (reads a
  // bag, records, trains), not when it is first used.
  for (const auto& [name, value] : values_) {
    if (IsRanged(name)) GetInt(name);
  }
}

std::string Args::Get(const std::string& name) const {
  const auto it = values_.find(name);
  return it != values_.end() ? it->second : Find(name).default_value;
}

void Args::OnlyThese(const std::string& what, const std::vector<std::string>& allowed) const {
  for (const auto& [name, value] : values_) {
    if (std::find(allowed.begin(), allowed.end(), name) != allowed.end()) continue;
    std::string takes;
    for (const std::string& a : allowed) takes += (takes.empty() ? "--" : ", --") + a;
    throw InvalidArgument(StrCat("copycat ", command_, ": --", name, " is not an option of ", what, "; ",
                                 what, " takes ", takes.empty() ? "no options" : takes));
  }
}

void Args::GoesWith(const std::vector<std::string>& options, const std::string& what) const {
  for (const std::string& name : options) {
    if (Has(name)) throw InvalidArgument(StrCat("copycat ", command_, ": --", name, " goes with ", what));
  }
}

std::vector<std::string> Args::GetAll(const std::string& name) const {
  Find(name);
  const auto it = all_values_.find(name);
  return it != all_values_.end() ? it->second : std::vector<std::string>{};
}

long Args::GetInt(const std::string& name) const {
  const std::string v = Get(name);
  long x = 0;
  bool ok = false;
  try {
    size_t used = 0;
    x = std::stol(v, &used);
    ok = used == v.size();
  } catch (const std::exception&) {
  }
  if (!ok) {
    throw InvalidArgument(
        StrCat("copycat ", command_, ": --", name, " is '", v, "'; expected an integer (at most 19 digits)"));
  }
  // Seeds: any value >= 0 (they are mixed into 64 bits).
  if (IsSeed(name)) {
    if (x < 0)
      throw InvalidArgument(StrCat("copycat ", command_, ": --", name, " is ", x, "; expected >= 0"));
  }
  for (const Range& r : kRanges) {
    if (name == r.name && (x < r.lo || x > r.hi)) {
      throw InvalidArgument(StrCat("copycat ", command_, ": --", name, " is ", x, "; expected an integer in ",
                                   r.lo, "..", r.hi));
    }
  }
  return x;
}

double Args::GetDouble(const std::string& name) const {
  const std::string v = Get(name);
  try {
    size_t used = 0;
    const double x = std::stod(v, &used);
    if (used == v.size() && std::isfinite(x)) return x;
  } catch (const std::exception&) {
  }
  throw InvalidArgument(
      StrCat("copycat ", command_, ": --", name, " is '", v, "'; expected a finite number"));
}

std::string Args::Usage() const {
  std::ostringstream os;
  os << "usage: copycat " << command_ << " [options]\n\n" << summary_ << "\n\noptions:\n";
  std::vector<Spec> lines = specs_;
  lines.push_back({"help", "show this help", false, ""});
  for (const auto& s : lines) {
    std::string left = "  --" + s.name + (s.takes_value ? " VALUE" : "");
    if (left.size() < 28) left.resize(28, ' ');
    os << left << " " << s.help;
    if (!s.default_value.empty()) os << " (default: " << s.default_value << ")";
    os << "\n";
  }
  return os.str();
}

}  // namespace copycat::cli
