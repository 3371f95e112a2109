// Claims on units of work in a shared directory (the experiment grid's cells, a robot's
// demonstrations): an atomic lock file that names its holder, so that processes sharing an
// output directory (shards, Slurm array tasks, a local run) never do the same unit at once.
//
// The lock file holds `host`, `pid`, `started` (Unix seconds) and a free-form `label` (the
// Slurm job, say). It is created whole and at once (written beside, then link(2)ed into
// place: atomic on local filesystems and NFS). While held, a heartbeat thread touches it, so
// its modification time says when its holder was last alive. A claim is stale when its
// holder is on this host and its pid is gone, or when its heartbeat is older than the
// timeout (a holder on another host, or a reused pid); a stale claim is taken over under a
// second short-lived lock, so that two processes never both take over the same claim.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace copycat::experiment {

// This machine's host name (gethostname).
std::string HostName();

struct ClaimHolder {
  std::string host, label;
  int64_t pid = 0;
  int64_t started = 0;           // Unix seconds
  double heartbeat_age = 0;      // seconds since the lock file was last touched
  bool readable = false;         // false: a lock file that does not parse (reported, judged by age)
  std::string Describe() const;  // "host vm pid 123 (label), started 2026-12-15 20:00:00, 4 s ago"
};

// The holder named by the lock file at `path`; false if there is none.
bool ReadClaim(const std::string& path, ClaimHolder* holder);
// Whether `holder` is gone: on this host with a dead pid, or silent for `timeout_seconds`.
bool IsStale(const ClaimHolder& holder, double timeout_seconds);

class ClaimLock {
 public:
  // Claims `path` for this process. Returns null when another live process holds it (its
  // holder in `*holder` if given). A stale claim is taken over; `*took_over` (if given) then
  // describes the previous holder, for the log. `timeout_seconds` also sets the heartbeat
  // (a tenth of it, at most every 60 s).
  static std::unique_ptr<ClaimLock> TryAcquire(const std::string& path, double timeout_seconds,
                                               const std::string& label = "", ClaimHolder* holder = nullptr,
                                               std::string* took_over = nullptr);
  // Blocks until the claim is this process's, polling twice a second; `log` (optional) hears
  // whom it waits for and of a take-over.
  static std::unique_ptr<ClaimLock> Acquire(const std::string& path, double timeout_seconds,
                                            const std::string& label = "",
                                            const std::function<void(const std::string&)>& log = nullptr);
  ~ClaimLock();  // stops the heartbeat and removes the lock file if it is still this claim's
  ClaimLock(const ClaimLock&) = delete;
  ClaimLock& operator=(const ClaimLock&) = delete;

  const std::string& path() const { return path_; }

 private:
  ClaimLock(std::string path, std::string content, double heartbeat_seconds);
  void Beat();

  std::string path_, content_;
  double heartbeat_seconds_;
  std::mutex mutex_;
  std::condition_variable stop_cv_;
  bool stop_ = false;
  std::thread heartbeat_;
};

}  // namespace copycat::experiment
