#include "copycat/nn/checkpoint.h"

#include <zlib.h>

#include <cstdio>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "copycat/common/check.h"
#include "copycat/common/paths.h"

namespace copycat::nn {
namespace {

constexpr char kMagic[12] = {'C', 'O', 'P', 'Y', 'C', 'A', 'T', 'C', 'K', 'P', 'T', '\n'};

template <typename T>
void Put(std::string& out, T value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}
void PutString(std::string& out, const std::string& s) {
  Put<uint64_t>(out, s.size());
  out.append(s);
}

class Reader {
 public:
  Reader(const std::string& bytes, size_t end, const std::string& source)
      : bytes_(bytes), end_(end), source_(source) {}
  void Need(size_t n, const char* what) const {
    if (pos_ + n > end_ || pos_ + n < pos_) {
      throw InvalidArgument(StrCat("checkpoint '", source_, "': truncated: ", what, " needs ", n,
                                   " bytes at offset ", pos_, " but the payload ends at ", end_));
    }
  }
  template <typename T>
  T Get(const char* what) {
    Need(sizeof(T), what);
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string GetString(const char* what) {
    const uint64_t n = Get<uint64_t>(what);
    Need(n, what);
    std::string s = bytes_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  void GetBytes(void* dst, size_t n, const char* what) {
    Need(n, what);
    std::memcpy(dst, bytes_.data() + pos_, n);
    pos_ += n;
  }
  size_t pos() const { return pos_; }

 private:
  const std::string& bytes_;
  size_t end_;
  const std::string& source_;
  size_t pos_ = 0;
};

}  // namespace

uint64_t Fnv1a(const char* data, size_t size) {
  uint64_t h = 1469598103934665603ULL;
  for (size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ULL;
  }
  return h;
}

void Checkpoint::AddAll(const std::vector<Param>& params) {
  for (const auto& p : params) Add(p.name, *p.value);
}

const Mat& Checkpoint::Get(const std::string& name, Eigen::Index rows, Eigen::Index cols) const {
  for (const auto& t : tensors) {
    if (t.name != name) continue;
    COPYCAT_CHECK_ARG(t.value.rows() == rows && t.value.cols() == cols, "checkpoint '", source, "': tensor '",
                      name, "' is ", t.value.rows(), "x", t.value.cols(), "; expected ", rows, "x", cols);
    return t.value;
  }
  throw InvalidArgument(StrCat("checkpoint '", source, "' (", kind, "): missing tensor '", name, "'"));
}

const std::string& Checkpoint::Blob(const std::string& name) const {
  for (const auto& [n, bytes] : blobs) {
    if (n == name) return bytes;
  }
  throw InvalidArgument(StrCat("checkpoint '", source, "' (", kind, "): missing blob '", name, "'"));
}

void Checkpoint::LoadInto(const std::vector<Param>& params) const {
  for (const auto& p : params) *p.value = Get(p.name, p.value->rows(), p.value->cols());
}

std::string Checkpoint::Serialize() const {
  std::string out(kMagic, sizeof(kMagic));
  Put<uint32_t>(out, kCheckpointVersion);
  Put<uint32_t>(out, sizeof(Scalar));
  PutString(out, kind);
  PutString(out, metadata);
  Put<uint64_t>(out, tensors.size());
  for (const auto& t : tensors) {
    PutString(out, t.name);
    Put<uint64_t>(out, static_cast<uint64_t>(t.value.rows()));
    Put<uint64_t>(out, static_cast<uint64_t>(t.value.cols()));
    out.append(reinterpret_cast<const char*>(t.value.data()), sizeof(Scalar) * t.value.size());
  }
  Put<uint64_t>(out, blobs.size());
  for (const auto& [name, bytes] : blobs) {
    // Blobs (simulator arenas) are mostly zeros: zlib level 1 makes them ~200x smaller.
    uLongf packed_size = compressBound(bytes.size());
    std::string packed(packed_size, '\0');
    if (compress2(reinterpret_cast<Bytef*>(packed.data()), &packed_size,
                  reinterpret_cast<const Bytef*>(bytes.data()), bytes.size(), 1) != Z_OK) {
      throw std::runtime_error(StrCat("checkpoint: compressing blob '", name, "' failed"));
    }
    packed.resize(packed_size);
    PutString(out, name);
    Put<uint64_t>(out, bytes.size());
    PutString(out, packed);
  }
  Put<uint64_t>(out, Fnv1a(out.data(), out.size()));
  return out;
}

Checkpoint Checkpoint::Parse(const std::string& bytes, const std::string& src) {
  COPYCAT_CHECK_ARG(bytes.size() >= sizeof(kMagic) && std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) == 0,
                    "checkpoint '", src, "': not a copycat checkpoint (bad magic bytes)");
  COPYCAT_CHECK_ARG(bytes.size() >= sizeof(kMagic) + 8 + 8, "checkpoint '", src, "': truncated: only ",
                    bytes.size(), " bytes");
  const size_t payload_end = bytes.size() - sizeof(uint64_t);
  Reader r(bytes, payload_end, src);
  char magic[sizeof(kMagic)];
  r.GetBytes(magic, sizeof(magic), "magic");
  const uint32_t version = r.Get<uint32_t>("version");
  COPYCAT_CHECK_ARG(version == 1 || version == kCheckpointVersion, "checkpoint '", src, "': format version ",
                    version, "; this build reads versions 1 to ", kCheckpointVersion);
  const uint32_t scalar_bytes = r.Get<uint32_t>("scalar size");
  COPYCAT_CHECK_ARG(scalar_bytes == sizeof(Scalar), "checkpoint '", src, "': stores ", scalar_bytes,
                    "-byte scalars; this build uses ", sizeof(Scalar));
  // The checksum guards everything; verify it before trusting any length field further.
  uint64_t stored;
  std::memcpy(&stored, bytes.data() + payload_end, sizeof(stored));
  COPYCAT_CHECK_ARG(stored == Fnv1a(bytes.data(), payload_end), "checkpoint '", src,
                    "': corrupted or truncated (checksum mismatch over ", payload_end, " bytes)");
  Checkpoint c;
  c.source = src;
  c.kind = r.GetString("kind");
  c.metadata = r.GetString("metadata");
  const uint64_t count = r.Get<uint64_t>("tensor count");
  for (uint64_t i = 0; i < count; ++i) {
    NamedTensor t;
    t.name = r.GetString("tensor name");
    const uint64_t rows = r.Get<uint64_t>("tensor rows");
    const uint64_t cols = r.Get<uint64_t>("tensor cols");
    COPYCAT_CHECK_ARG(rows < (1u << 30) && cols < (1u << 30), "checkpoint '", src, "': tensor '", t.name,
                      "' has an implausible shape ", rows, "x", cols);
    // The data must be in the file before anything is allocated for it.
    r.Need(sizeof(Scalar) * rows * cols, "tensor data");
    t.value.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    r.GetBytes(t.value.data(), sizeof(Scalar) * rows * cols, "tensor data");
    for (Eigen::Index k = 0; k < t.value.size(); ++k) {
      COPYCAT_CHECK_ARG(std::isfinite(t.value.data()[k]), "checkpoint '", src, "': tensor '", t.name,
                        "' holds a non-finite value (", t.value.data()[k], ") at element ", k);
    }
    c.tensors.push_back(std::move(t));
  }
  const uint64_t nblobs = r.Get<uint64_t>("blob count");
  for (uint64_t i = 0; i < nblobs; ++i) {
    std::string name = r.GetString("blob name");
    if (version == 1) {
      c.blobs.emplace_back(std::move(name), r.GetString("blob bytes"));
      continue;
    }
    const uint64_t raw_size = r.Get<uint64_t>("blob size");
    const std::string packed = r.GetString("blob bytes");
    // zlib expands at most ~1032:1, so a larger claim is a lie; refuse it before allocating.
    COPYCAT_CHECK_ARG(raw_size <= packed.size() * uint64_t{1032} + 64 && raw_size < (uint64_t{1} << 34),
                      "checkpoint '", src, "': blob '", name, "' claims ", raw_size, " bytes from ", packed.size(),
                      " compressed bytes; expected at most ", packed.size() * uint64_t{1032} + 64);
    std::string bytes(raw_size, '\0');
    uLongf out_size = raw_size;
    const int rc = uncompress(reinterpret_cast<Bytef*>(bytes.data()), &out_size,
                              reinterpret_cast<const Bytef*>(packed.data()), packed.size());
    COPYCAT_CHECK_ARG(rc == Z_OK && out_size == raw_size, "checkpoint '", src, "': blob '", name,
                      "' does not decompress to its recorded size");
    c.blobs.emplace_back(std::move(name), std::move(bytes));
  }
  COPYCAT_CHECK_ARG(r.pos() == payload_end, "checkpoint '", src, "': ", payload_end - r.pos(),
                    " unexpected bytes after the last tensor");
  return c;
}

void Checkpoint::Save(const std::string& path) const {
  WriteFileAtomic(path, Serialize(), "checkpoint");
}

Checkpoint Checkpoint::Load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  COPYCAT_CHECK_ARG(in.good(), "checkpoint '", path, "': cannot be opened (missing or unreadable)");
  std::stringstream ss;
  ss << in.rdbuf();
  return Parse(ss.str(), path);
}

}  // namespace copycat::nn
