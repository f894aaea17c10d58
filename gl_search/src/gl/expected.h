// Result-or-error for the context and technique factories: a failure is a value with a message,
// so callers decide whether it is fatal (a named backend) or a reason to fall back (auto).
#pragma once
#include <string>
#include <utility>

namespace kcbp::gl {

template <class T>
class Expected {
 public:
  Expected(T value) : value_(std::move(value)), ok_(true) {}  // NOLINT: implicit on purpose
  static Expected failure(std::string error) { return Expected(std::move(error), 0); }

  bool ok() const { return ok_; }
  T& value() { return value_; }
  const std::string& error() const { return error_; }

 private:
  Expected(std::string error, int) : error_(std::move(error)), ok_(false) {}
  T value_{};
  std::string error_;
  bool ok_;
};

}  // namespace kcbp::gl
