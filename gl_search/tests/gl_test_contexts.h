// Which GL backends and contexts the tests run, and the policy for a context the machine lacks:
// the test fails, unless KCBP_GL_ALLOW_MISSING=1, where it is skipped with the reason printed.
#pragma once
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "kcbp/support_search.h"

namespace kcbp::test {

struct GlCombo {
  std::string backend;  // gl-zbuffer, gl-pingpong, gl-compute
  std::string context;  // osmesa, egl-surfaceless, egl-device
};

inline void PrintTo(const GlCombo& c, std::ostream* os) { *os << c.backend << " on " << c.context; }

const std::vector<std::string>& gl_backends();
const std::vector<std::string>& gl_contexts();
std::vector<GlCombo> all_gl_combos();
std::string combo_test_name(const ::testing::TestParamInfo<GlCombo>& info);  // "pingpong_egl_device"
std::string context_test_name(const ::testing::TestParamInfo<std::string>& info);  // "egl_device"

bool missing_gl_allowed();  // KCBP_GL_ALLOW_MISSING=1

// The search for a combo, made once per test program and shared by its tests; nullptr with
// *out_why when it cannot be made (the same reason on every later call).
std::shared_ptr<SupportSearch> cached_gl_search(const GlCombo& combo, std::string* out_why);

// Sets (or unsets, value == nullptr) an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value);
  ~ScopedEnv();
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  std::string name_, old_;
  bool had_old_;
};

}  // namespace kcbp::test

// In a test body: binds `var` to the combo's search or ends the test per the policy above.
#define KCBP_GL_SEARCH_OR_RETURN(var, combo)                                                             \
  std::string var##_why;                                                                                  \
  const std::shared_ptr<::kcbp::SupportSearch> var = ::kcbp::test::cached_gl_search(combo, &var##_why);  \
  if (!var) {                                                                                             \
    if (::kcbp::test::missing_gl_allowed()) GTEST_SKIP() << "KCBP_GL_ALLOW_MISSING=1: " << var##_why;     \
    FAIL() << var##_why << "\n(set KCBP_GL_ALLOW_MISSING=1 only where this context is known to be absent)"; \
  }
