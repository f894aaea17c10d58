// The CLI's one mapping from an exception escaping a subcommand to a message and an exit code:
// 2 bad input (a file, an option), 3 a backend that cannot run here, 1 anything else (a bug).
#pragma once
#include <cstdio>
#include <exception>

#include "kcbp/error.h"

namespace kcbp::cli {

// Call only inside a catch block: rethrows the exception in flight to classify it.
inline int report_current_exception(const char* command) {
  try {
    throw;
  } catch (const InputError& e) {
    std::fprintf(stderr, "kcbp %s: %s\n", command, e.what());
    return 2;
  } catch (const BackendError& e) {
    std::fprintf(stderr, "kcbp %s: %s\n", command, e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kcbp %s: internal error: %s\n", command, e.what());
    return 1;
  }
}

}  // namespace kcbp::cli
