#include "copycat/experiment/claim.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>

#include "copycat/common/check.h"

namespace copycat::experiment {
namespace {

// The lock file's bytes; false if it does not exist (or vanished while read).
bool ReadText(const std::string& path, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in.good()) return false;
  std::stringstream ss;
  ss << in.rdbuf();
  *text = ss.str();
  return true;
}

// Seconds since the file was last modified (0 if it cannot be read).
double AgeSeconds(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return 0;
  timespec now{};
  ::clock_gettime(CLOCK_REALTIME, &now);
  return static_cast<double>(now.tv_sec - st.st_mtim.tv_sec) +
         1e-9 * static_cast<double>(now.tv_nsec - st.st_mtim.tv_nsec);
}

bool Parse(const std::string& text, ClaimHolder* h) {
  std::istringstream in(text);
  bool host = false, pid = false, started = false;
  for (std::string line; std::getline(in, line);) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) return false;
    const std::string key = line.substr(0, eq), value = line.substr(eq + 1);
    try {
      if (key == "host") {
        h->host = value;
        host = !value.empty();
      } else if (key == "pid") {
        h->pid = std::stoll(value);
        pid = true;
      } else if (key == "started") {
        h->started = std::stoll(value);
        started = true;
      } else if (key == "label") {
        h->label = value;
      }
    } catch (const std::exception&) {
      return false;
    }
  }
  return host && pid && started;
}

std::string Error(const std::string& what, const std::string& path) {
  return StrCat("claim '", path, "': cannot ", what, " (", std::strerror(errno), ")");
}

}  // namespace

std::string HostName() {
  char name[256] = {};
  if (::gethostname(name, sizeof(name) - 1) != 0) return "unknown-host";
  return name;
}

std::string ClaimHolder::Describe() const {
  if (!readable)
    return StrCat("an unreadable lock file, last touched ", static_cast<int64_t>(heartbeat_age), " s ago");
  char when[64] = "?";
  const time_t t = static_cast<time_t>(started);
  tm local{};
  if (::localtime_r(&t, &local) != nullptr) std::strftime(when, sizeof(when), "%Y-%m-%d %H:%M:%S", &local);
  return StrCat("host ", host, " pid ", pid, label.empty() ? "" : " (" + label + ")", ", started ", when,
                ", alive ", static_cast<int64_t>(heartbeat_age), " s ago");
}

bool ReadClaim(const std::string& path, ClaimHolder* holder) {
  std::string text;
  if (!ReadText(path, &text)) return false;
  ClaimHolder h;
  h.readable = Parse(text, &h);
  h.heartbeat_age = AgeSeconds(path);
  *holder = h;
  return true;
}

bool IsStale(const ClaimHolder& h, double timeout_seconds) {
  if (h.heartbeat_age > timeout_seconds) return true;
  if (!h.readable || h.host != HostName() || h.pid <= 0) return false;
  return ::kill(static_cast<pid_t>(h.pid), 0) != 0 && errno == ESRCH;
}

std::unique_ptr<ClaimLock> ClaimLock::TryAcquire(const std::string& path, double timeout_seconds,
                                                 const std::string& label, ClaimHolder* holder,
                                                 std::string* took_over) {
  COPYCAT_CHECK_ARG(timeout_seconds > 0, "claim '", path, "': the stale timeout must be > 0 s");
  static std::atomic<uint64_t> counter{0};
  const uint64_t nonce = counter++;
  const std::string content =
      StrCat("host=", HostName(), "\npid=", ::getpid(), "\nstarted=", std::time(nullptr), "\nlabel=", label,
             "\nnonce=", nonce, "\n");
  const std::string mine = StrCat(path, ".", HostName(), ".", ::getpid(), ".", nonce, ".new");
  {
    std::ofstream out(mine, std::ios::binary | std::ios::trunc);
    COPYCAT_CHECK_ARG(out.good(), Error("write its new lock file '" + mine + "'", path));
    out << content;
    out.flush();
    COPYCAT_CHECK_ARG(out.good(), Error("write its new lock file '" + mine + "'", path));
  }
  struct Cleanup {
    std::string file;
    ~Cleanup() { ::unlink(file.c_str()); }
  } cleanup{mine};
  const double heartbeat = std::min(60.0, timeout_seconds / 10);
  const std::string guard = path + ".takeover";
  for (int attempt = 0; attempt < 8; ++attempt) {
    if (::link(mine.c_str(), path.c_str()) == 0) {
      return std::unique_ptr<ClaimLock>(new ClaimLock(path, content, heartbeat));
    }
    COPYCAT_CHECK_ARG(errno == EEXIST, Error("create its lock file", path));
    std::string before;
    ClaimHolder h;
    if (!ReadText(path, &before) || !ReadClaim(path, &h)) continue;  // released meanwhile: try again
    if (!IsStale(h, timeout_seconds)) {
      if (holder != nullptr) *holder = h;
      return nullptr;
    }
    // Stale: take it over under the guard, if its content is still the one judged stale.
    if (::link(mine.c_str(), guard.c_str()) != 0) {
      COPYCAT_CHECK_ARG(errno == EEXIST, Error("create its take-over lock '" + guard + "'", path));
      if (AgeSeconds(guard) > 60) {
        ::unlink(guard.c_str());  // a take-over that died half-way: a take-over takes milliseconds
        continue;
      }
      if (holder != nullptr) *holder = h;  // another process is taking it over right now
      return nullptr;
    }
    std::string now;
    const bool same = ReadText(path, &now) && now == before;
    if (same) ::unlink(path.c_str());
    const bool ours = same && ::link(mine.c_str(), path.c_str()) == 0;
    ::unlink(guard.c_str());
    if (ours) {
      if (took_over != nullptr) *took_over = h.Describe();
      return std::unique_ptr<ClaimLock>(new ClaimLock(path, content, heartbeat));
    }
  }
  ClaimHolder h;
  if (holder != nullptr && ReadClaim(path, &h)) *holder = h;
  return nullptr;
}

std::unique_ptr<ClaimLock> ClaimLock::Acquire(const std::string& path, double timeout_seconds,
                                              const std::string& label,
                                              const std::function<void(const std::string&)>& log) {
  for (bool waited = false;;) {
    ClaimHolder holder;
    std::string took_over;
    auto lock = TryAcquire(path, timeout_seconds, label, &holder, &took_over);
    if (!took_over.empty() && log) log(StrCat("took over the stale claim '", path, "' (", took_over, ")"));
    if (lock) return lock;
    if (!waited && log) log(StrCat("waiting for '", path, "', held by ", holder.Describe()));
    waited = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
}

ClaimLock::ClaimLock(std::string path, std::string content, double heartbeat_seconds)
    : path_(std::move(path)), content_(std::move(content)), heartbeat_seconds_(heartbeat_seconds) {
  heartbeat_ = std::thread([this] { Beat(); });
}

void ClaimLock::Beat() {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto period = std::chrono::duration<double>(heartbeat_seconds_);
  while (!stop_cv_.wait_for(lock, period, [this] { return stop_; })) {
    std::string text;
    // Touch only our own claim (never one that took this over after a long stall).
    if (ReadText(path_, &text) && text == content_) ::utimensat(AT_FDCWD, path_.c_str(), nullptr, 0);
  }
}

ClaimLock::~ClaimLock() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  stop_cv_.notify_all();
  heartbeat_.join();
  std::string text;
  if (ReadText(path_, &text) && text == content_) ::unlink(path_.c_str());
}

}  // namespace copycat::experiment
