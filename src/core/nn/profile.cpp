#include "copycat/nn/profile.h"

#include <chrono>
#include <cstring>

#include "copycat/common/check.h"

namespace copycat::nn::profile {

std::atomic<bool> g_enabled{false};

void SetEnabled(bool on) { g_enabled.store(on, std::memory_order_relaxed); }

namespace {

int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct Key {
  const char* name;
  Eigen::Index m, n, k;
};

}  // namespace

struct Tally {
  std::vector<Key> keys;
  std::vector<Part> parts;
  Scope* current = nullptr;

  int Slot(const char* name, Eigen::Index m, Eigen::Index n, Eigen::Index k) {
    for (size_t i = 0; i < keys.size(); ++i) {
      const Key& key = keys[i];
      if (key.m == m && key.n == n && key.k == k && (key.name == name || std::strcmp(key.name, name) == 0))
        return static_cast<int>(i);
    }
    keys.push_back({name, m, n, k});
    Part p;
    p.gemm = m > 0;
    p.name = p.gemm ? StrCat(name, " ", m, " x ", n, " x ", k) : std::string(name);
    parts.push_back(p);
    return static_cast<int>(parts.size() - 1);
  }
};

namespace {
thread_local Tally t_tally;
}

void Scope::Enter(const char* name, Eigen::Index m, Eigen::Index n, Eigen::Index k) {
  Tally& t = t_tally;
  slot_ = t.Slot(name, m, n, k);
  Part& p = t.parts[static_cast<size_t>(slot_)];
  ++p.calls;
  if (m > 0) p.flops += 2.0 * static_cast<double>(m) * static_cast<double>(n) * static_cast<double>(k);
  const int64_t now = NowNs();
  parent_ = t.current;
  if (parent_ != nullptr) {  // the outer scope's clock stops while this one runs
    t.parts[static_cast<size_t>(parent_->slot_)].seconds +=
        1e-9 * static_cast<double>(now - parent_->since_ns_);
  }
  t.current = this;
  since_ns_ = now;
}

void Scope::Leave() {
  Tally& t = t_tally;
  const int64_t now = NowNs();
  t.parts[static_cast<size_t>(slot_)].seconds += 1e-9 * static_cast<double>(now - since_ns_);
  t.current = parent_;
  if (parent_ != nullptr) parent_->since_ns_ = now;
}

void Reset() {
  Tally& t = t_tally;
  for (Part& p : t.parts) {
    p.seconds = 0;
    p.calls = 0;
    p.flops = 0;
  }
}

std::vector<Part> Parts() { return t_tally.parts; }

}  // namespace copycat::nn::profile
