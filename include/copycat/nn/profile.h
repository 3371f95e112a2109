// Where a training iteration's time goes: an opt-in tally, per thread, of the named parts of
// the nn core (each matrix product by its shape, BatchNorm, the activations, Adam, sampling,
// ...). Off by default: a Scope then costs one relaxed load and a branch. `copycat bench nn`
// turns it on for its breakdown of the FCA iteration.
//
// Scopes nest and their times are exclusive: while an inner scope runs, the outer one's clock
// stops, so the parts add up to the time spent inside any scope.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

namespace copycat::nn::profile {

extern std::atomic<bool> g_enabled;
inline bool Enabled() { return g_enabled.load(std::memory_order_relaxed); }
void SetEnabled(bool on);  // process-wide

// One named part: its time, how often it ran and, for a product, its FLOPs (2 m n k a call).
struct Part {
  std::string name;
  double seconds = 0;
  int64_t calls = 0;
  double flops = 0;
  bool gemm = false;
};
void Reset();               // this thread's tally
std::vector<Part> Parts();  // this thread's tally, in the order the parts first ran

class Scope {
 public:
  // `name` must outlive the tally (a string literal). A product's scope carries its shape:
  // C is m x n, k inner terms; it is tallied as "<name> m x n x k".
  explicit Scope(const char* name) {
    if (Enabled()) Enter(name, 0, 0, 0);
  }
  Scope(const char* name, Eigen::Index m, Eigen::Index n, Eigen::Index k) {
    if (Enabled()) Enter(name, m, n, k);
  }
  ~Scope() {
    if (slot_ >= 0) Leave();
  }
  Scope(const Scope&) = delete;
  Scope& operator=(const Scope&) = delete;

 private:
  void Enter(const char* name, Eigen::Index m, Eigen::Index n, Eigen::Index k);
  void Leave();
  int slot_ = -1;
  Scope* parent_ = nullptr;
  int64_t since_ns_ = 0;
  friend struct Tally;
};

}  // namespace copycat::nn::profile
