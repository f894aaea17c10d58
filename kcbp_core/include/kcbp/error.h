// Errors kcbp reports to its callers. Every message names the thing at fault (file, mesh,
// option, value) so that a user can act on it without reading the code.
#pragma once
#include <stdexcept>
#include <string>

namespace kcbp {

// Bad input: a file, a point set, an option value. Derives from std::invalid_argument so that
// the Python bindings raise ValueError.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A backend that cannot run on this machine (no GL library, no context, a shader that fails).
class BackendError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace kcbp
