#include "copycat/common/progress.h"

#include <unistd.h>

#include <algorithm>
#include <iostream>

#include "copycat/common/table.h"

namespace copycat {
namespace {

std::string Duration(double s) {
  if (!(s >= 0) || s > 1e7) return "?";
  const auto t = static_cast<long long>(s + 0.5);
  if (t < 60) return Format("%lld s", t);
  if (t < 3600) return Format("%lld min %02lld s", t / 60, t % 60);
  return Format("%lld h %02lld min", t / 3600, (t / 60) % 60);
}

}  // namespace

Progress::Progress(std::string label, double total, std::string unit)
    : Progress(std::move(label), total, std::move(unit), &std::cerr, ::isatty(STDERR_FILENO) == 1, 10.0) {}

Progress::Progress(std::string label, double total, std::string unit, std::ostream* out, bool tty,
                   double period_s)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      out_(out),
      tty_(tty),
      period_s_(tty ? 0.2 : period_s),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

Progress::~Progress() { Finish(); }

void Progress::Add(double n) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ += n;
  Show(false);
}

void Progress::Set(double done) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ = done;
  Show(false);
}

void Progress::Resume(double done) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ = base_ = done;
}

void Progress::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  if (shown_) Show(true);  // a job too short to have shown a line stays silent
  finished_ = true;
}

void Progress::Show(bool final) {
  if (finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!final && std::chrono::duration<double>(now - last_).count() < period_s_) return;
  last_ = now;
  shown_ = true;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = (done_ - base_) / std::max(elapsed, 1e-9);
  std::string line = Format("%s: %.0f/%.0f %s (%.0f%%), %.0f/s", label_.c_str(), done_, total_, unit_.c_str(),
                            100.0 * done_ / std::max(total_, 1e-9), rate);
  line +=
      final ? ", done in " + Duration(elapsed) : ", ETA " + Duration((total_ - done_) / std::max(rate, 1e-9));
  if (tty_) {
    *out_ << "\r\033[K" << line << (final ? "\n" : "") << std::flush;
  } else {
    *out_ << line << "\n" << std::flush;
  }
}

}  // namespace copycat
