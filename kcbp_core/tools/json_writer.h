// A minimal JSON writer for the CLI's --json output: numbers with full double precision.
#pragma once
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace kcbp::cli {

class JsonWriter {
 public:
  JsonWriter& key(const std::string& k) { sep(); out_ += '"' + k + "\":"; fresh_ = true; return *this; }
  JsonWriter& value(double v) {
    sep();
    if (!std::isfinite(v)) { out_ += "null"; return *this; }  // JSON has no NaN or infinity
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    out_ += buf;
    return *this;
  }
  JsonWriter& value(long long v) { sep(); out_ += std::to_string(v); return *this; }
  JsonWriter& value(int v) { return value(static_cast<long long>(v)); }
  JsonWriter& value(unsigned v) { return value(static_cast<long long>(v)); }
  JsonWriter& value(bool v) { sep(); out_ += v ? "true" : "false"; return *this; }
  JsonWriter& value(const std::string& s) {
    sep();
    out_ += '"';
    for (char c : s) {
      if (c == '"' || c == '\\') out_ += '\\', out_ += c;
      else if (static_cast<unsigned char>(c) < 0x20) { char b[8]; std::snprintf(b, sizeof b, "\\u%04x", c); out_ += b; }
      else out_ += c;
    }
    out_ += '"';
    return *this;
  }
  JsonWriter& value(const glm::dvec3& v) { begin_array(); value(v.x).value(v.y).value(v.z); return end_array(); }
  template <class T> JsonWriter& array(const std::vector<T>& xs) { begin_array(); for (const auto& x : xs) value(x); return end_array(); }
  JsonWriter& begin_object() { sep(); out_ += '{'; fresh_ = true; return *this; }
  JsonWriter& end_object() { out_ += '}'; fresh_ = false; return *this; }
  JsonWriter& begin_array() { sep(); out_ += '['; fresh_ = true; return *this; }
  JsonWriter& end_array() { out_ += ']'; fresh_ = false; return *this; }
  const std::string& str() const { return out_; }

 private:
  void sep() { if (!fresh_) out_ += ','; fresh_ = false; }
  std::string out_;
  bool fresh_ = true;
};

}  // namespace kcbp::cli
