// Strict command-line parsing for the CLI: every bad value names its option.
#pragma once
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "kcbp/error.h"

namespace kcbp::cli {

class Args {
 public:
  Args(int argc, char** argv) : args_(argv + 1, argv + argc) {}
  bool done() const { return pos_ >= args_.size(); }
  const std::string& peek() const { return args_[pos_]; }
  std::string next() { return args_[pos_++]; }
  // The value after option `name`.
  std::string value(const std::string& name) {
    if (done()) throw InputError("option " + name + " needs a value");
    return next();
  }
  long long integer(const std::string& name, long long lo, long long hi) {
    const std::string s = value(name);
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || *end || errno || v < lo || v > hi)
      throw InputError("option " + name + " must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got '" + s + "'");
    return v;
  }
  double real(const std::string& name, double lo, double hi) {
    const std::string s = value(name);
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end || !std::isfinite(v) || v < lo || v > hi) {
      char range[64];
      std::snprintf(range, sizeof range, "[%g, %g]", lo, hi);
      throw InputError("option " + name + " must be a number in " + range + ", got '" + s + "'");
    }
    return v;
  }

 private:
  std::vector<std::string> args_;
  size_t pos_ = 0;
};

}  // namespace kcbp::cli
