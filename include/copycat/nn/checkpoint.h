// One versioned binary checkpoint format for every trained model.
//
// Layout (little-endian):
//   "COPYCATCKPT\n" (12 bytes) | u32 format version | u32 scalar bytes (4 or 8)
//   | str kind | str metadata (YAML: architecture, obs mode, history, normaliser,
//     resolved options, ...) | u64 tensor count | per tensor: str name, u64 rows, u64 cols,
//     rows*cols scalars (column-major) | u64 blob count | per blob: str name, u64 size,
//     str zlib-compressed bytes
//   | u64 FNV-1a checksum of every byte before it
// (str = u64 length + bytes). Save writes a temporary file and renames it, so a crash never
// leaves a half-written checkpoint under the final name. Load reports a wrong file type,
// an unsupported version, truncation (with offsets), a checksum mismatch, or a missing /
// mis-shaped tensor, always naming the file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "copycat/nn/types.h"

namespace copycat::nn {

// Version 2 compresses blobs; version 1 files (raw blobs) are still read.
inline constexpr uint32_t kCheckpointVersion = 2;

struct NamedTensor {
  std::string name;
  Mat value;
};

class Checkpoint {
 public:
  std::string kind;      // e.g. "policy/fca", "expert/trpo"
  std::string metadata;  // YAML text
  std::vector<NamedTensor> tensors;
  std::vector<std::pair<std::string, std::string>> blobs;  // opaque bytes (e.g. simulator state)

  void Add(const std::string& name, const Mat& value) { tensors.push_back({name, value}); }
  // Every value the tensors hold: an upper bound on what a model built from this file may
  // allocate for its parameters (checked before building one from the metadata's sizes).
  int64_t TotalValues() const {
    int64_t n = 0;
    for (const auto& t : tensors) n += static_cast<int64_t>(t.value.size());
    return n;
  }
  void AddAll(const std::vector<Param>& params);
  // The tensor `name`; throws if absent or not rows x cols.
  const Mat& Get(const std::string& name, Eigen::Index rows, Eigen::Index cols) const;
  // Copies the stored tensors into params (each must be present with the same shape).
  void LoadInto(const std::vector<Param>& params) const;
  // The blob `name`; throws if absent.
  const std::string& Blob(const std::string& name) const;

  void Save(const std::string& path) const;
  static Checkpoint Load(const std::string& path);
  // Serialisation without a file (the policy node's hot swap validates before switching).
  std::string Serialize() const;
  static Checkpoint Parse(const std::string& bytes, const std::string& source);

  std::string source;  // where it was loaded from (for messages)
};

uint64_t Fnv1a(const char* data, size_t size);

}  // namespace copycat::nn
