// A 64-bit FNV-1a hash of bytes, for telling data apart (not for security): the content hash
// of demonstrations (data::DemoSet::ContentHash) and the grouping of a batch's repeated
// samples (nn::Hscic). Chain calls by passing the last value as `h`.
#pragma once

#include <cstddef>
#include <cstdint>

namespace copycat {

constexpr uint64_t kFnv1aOffset = 0xcbf29ce484222325ull;

inline uint64_t Fnv1a(const void* data, size_t bytes, uint64_t h = kFnv1aOffset) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  return h;
}

}  // namespace copycat
