// Flat JSON objects, written one key at a time: every `--json` output and results file.
// Values are strings, numbers, booleans or arrays of numbers; non-finite numbers are written as null
// (JSON has no NaN).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace copycat {

class JsonObject {
 public:
  JsonObject& Add(const char* key, const std::string& v);
  JsonObject& Add(const char* key, const char* v) { return Add(key, std::string(v)); }
  JsonObject& Add(const char* key, int64_t v);
  JsonObject& Add(const char* key, int v) { return Add(key, static_cast<int64_t>(v)); }
  JsonObject& Add(const char* key, double v);
  JsonObject& Add(const char* key, bool v);
  JsonObject& Add(const char* key, const std::vector<double>& v);
  JsonObject& Add(const char* key, const JsonObject& nested);  // an object inside this one
  // As a field visitor (T::Fields(record, writer)).
  template <typename T>
  void operator()(const char* key, const T& v) {
    Add(key, v);
  }
  std::string Finish() const { return out_.empty() ? "{}" : out_ + "}"; }

 private:
  void Key(const char* key);
  std::string out_;
};

}  // namespace copycat
