#include "copycat/common/json.h"

#include <cmath>

#include "copycat/common/table.h"

namespace copycat {

void JsonObject::Key(const char* key) {
  out_ += out_.empty() ? "{\"" : ", \"";
  out_ += key;
  out_ += "\": ";
}

JsonObject& JsonObject::Add(const char* key, const std::string& v) {
  Key(key);
  out_ += '"';
  for (char c : v) {
    if (c == '"' || c == '\\') {
      out_ += '\\';
      out_ += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out_ += Format("\\u%04x", static_cast<unsigned char>(c));
    } else {
      out_ += c;
    }
  }
  out_ += '"';
  return *this;
}

JsonObject& JsonObject::Add(const char* key, const JsonObject& nested) {
  Key(key);
  out_ += nested.Finish();
  return *this;
}

JsonObject& JsonObject::Add(const char* key, int64_t v) {
  Key(key);
  out_ += std::to_string(v);
  return *this;
}

JsonObject& JsonObject::Add(const char* key, bool v) {
  Key(key);
  out_ += v ? "true" : "false";
  return *this;
}

namespace {

std::string Number(double v) { return std::isfinite(v) ? Format("%.10g", v) : "null"; }

}  // namespace

JsonObject& JsonObject::Add(const char* key, double v) {
  Key(key);
  out_ += Number(v);
  return *this;
}

JsonObject& JsonObject::Add(const char* key, const std::vector<double>& v) {
  Key(key);
  out_ += '[';
  for (size_t i = 0; i < v.size(); ++i) out_ += (i ? ", " : "") + Number(v[i]);
  out_ += ']';
  return *this;
}

}  // namespace copycat
