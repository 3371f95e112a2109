// Seeded random numbers with a portable, bit-reproducible stream.
//
// std::uniform_real_distribution and std::normal_distribution are implementation-defined,
// so the same seed could give different numbers on another standard library. Rng draws
// its own doubles from std::mt19937_64 so that "same seed => bit-identical results" holds
// across toolchains, not only within one binary.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>

namespace copycat {

// SplitMix64 finaliser: decorrelates (seed, stream) pairs used to seed independent streams.
inline uint64_t MixSeed(uint64_t seed, uint64_t stream) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

class Rng {
 public:
  explicit Rng(uint64_t seed = 0) : engine_(seed) {}

  void Seed(uint64_t seed) {
    engine_.seed(seed);
    has_spare_normal_ = false;
  }

  // Uniform in [0, 1) with 53 random bits.
  double Uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double low, double high) { return low + (high - low) * Uniform01(); }

  // Standard normal (Marsaglia polar method; deterministic given the engine state).
  double Normal() {
    if (has_spare_normal_) {
      has_spare_normal_ = false;
      return spare_normal_;
    }
    double u, v, s;
    do {
      u = 2.0 * Uniform01() - 1.0;
      v = 2.0 * Uniform01() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_normal_ = v * f;
    has_spare_normal_ = true;
    return u * f;
  }

  // Uniform integer in [0, n).
  uint64_t Below(uint64_t n) {
    // Rejection sampling keeps it unbiased.
    const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    uint64_t x;
    do {
      x = engine_();
    } while (x >= limit);
    return x % n;
  }

  uint64_t NextU64() { return engine_(); }

  // The full generator state as text (engine + cached normal), for exact resumption.
  std::string SaveState() const {
    std::ostringstream os;
    os << engine_ << ' ' << has_spare_normal_ << ' ';
    os << std::hexfloat << spare_normal_;
    return os.str();
  }
  bool RestoreState(const std::string& text) {
    std::istringstream is(text);
    std::string spare;
    is >> engine_ >> has_spare_normal_ >> spare;
    if (is.fail()) return false;
    spare_normal_ = std::strtod(spare.c_str(), nullptr);
    return true;
  }
  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
  double spare_normal_ = 0.0;
  bool has_spare_normal_ = false;
};

}  // namespace copycat
