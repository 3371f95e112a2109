// A progress line on stderr for long jobs (record, evaluate, train): done / total, the rate
// and an ETA. On a terminal it is redrawn in place at most five times a second; otherwise
// (a log file, CI) one line is printed every 10 s. Nothing goes to stdout, so a command's
// machine-readable output stays clean. Thread-safe.
#pragma once

#include <chrono>
#include <mutex>
#include <ostream>
#include <string>

namespace copycat {

class Progress {
 public:
  // `unit` names what is counted ("transitions", "episodes", "iterations").
  Progress(std::string label, double total, std::string unit);
  // For tests: the stream, whether it is a terminal, and the line period off a terminal.
  Progress(std::string label, double total, std::string unit, std::ostream* out, bool tty, double period_s);
  ~Progress();  // Finish()
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void Add(double n);
  void Set(double done);
  // Work done before this process started (a resumed run): counted as done, not in the rate.
  void Resume(double done);
  // The last line (done, elapsed, mean rate); called once, by the destructor at the latest.
  void Finish();

 private:
  void Show(bool final);  // with mutex_ held

  std::string label_, unit_;
  double total_, done_ = 0, base_ = 0;
  std::ostream* out_;
  bool tty_, finished_ = false, shown_ = false;
  double period_s_;
  std::chrono::steady_clock::time_point start_, last_;
  std::mutex mutex_;
};

}  // namespace copycat
