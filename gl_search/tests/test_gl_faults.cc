// Failure paths: a named GL backend that cannot run throws BackendError saying why; "auto" falls
// back to the CPU and logs it; bad names are InputErrors. Faults are injected through
// KCBP_GL_FAULT (src/gl/faults.h), which forces the input of the real failure code.
#include <gtest/gtest.h>

#include "gl/gl_context.h"
#include "gl_test_contexts.h"
#include "kcbp/backends.h"
#include "kcbp/error.h"
#include "support_problems.h"

namespace kcbp::test {
namespace {

// The message of the BackendError that making this combo throws, or "" if none was thrown.
std::string backend_error(const GlCombo& combo) {
  BackendRequest request;
  request.backend = combo.backend;
  request.gl = combo.context;
  try {
    make_support_search(request);
  } catch (const BackendError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

class GlFaultTest : public ::testing::TestWithParam<GlCombo> {
 protected:
  // Faults that need a working context first (shader, oldgl) only say something where one exists.
  void SetUp() override {
    std::string why;
    ScopedEnv no_fault("KCBP_GL_FAULT", nullptr);
    working_ = cached_gl_search(GetParam(), &why) != nullptr;
    why_ = why;
  }
  bool working_ = false;
  std::string why_;
};

TEST_P(GlFaultTest, MissingLibraryIsABackendErrorNamingTheLibrary) {
  ScopedEnv fault("KCBP_GL_FAULT", "nolib");
  const std::string message = backend_error(GetParam());
  EXPECT_TRUE(contains(message, GetParam().context == "osmesa" ? "libOSMesa" : "libEGL")) << message;
  EXPECT_TRUE(contains(message, "KCBP_GL_FAULT=nolib")) << message;
}

TEST_P(GlFaultTest, RefusedContextIsABackendError) {
  if (!working_) {
    if (missing_gl_allowed()) GTEST_SKIP() << why_;
    FAIL() << why_;
  }
  ScopedEnv fault("KCBP_GL_FAULT", "nocontext");
  const std::string message = backend_error(GetParam());
  EXPECT_TRUE(contains(message, "refused every GL core version")) << message;
}

TEST_P(GlFaultTest, ShaderCompileFailureCarriesTheDriverLog) {
  if (!working_) {
    if (missing_gl_allowed()) GTEST_SKIP() << why_;
    FAIL() << why_;
  }
  ScopedEnv fault("KCBP_GL_FAULT", "shader");
  const std::string message = backend_error(GetParam());
  EXPECT_TRUE(contains(message, GetParam().backend + ": shader")) << message;
  EXPECT_TRUE(contains(message, "failed to compile")) << message;
  EXPECT_TRUE(contains(message, "injected_by_KCBP_GL_FAULT_shader")) << "the driver's log is missing: " << message;
}

TEST_P(GlFaultTest, TooOldGlIsABackendError) {
  if (!working_) {
    if (missing_gl_allowed()) GTEST_SKIP() << why_;
    FAIL() << why_;
  }
  ScopedEnv fault("KCBP_GL_FAULT", "oldgl");
  const std::string message = backend_error(GetParam());
  EXPECT_TRUE(contains(message, "GL 3.0 is too old")) << message;
}

TEST_P(GlFaultTest, BackendWorksAgainOnceTheFaultIsGone) {
  {
    ScopedEnv fault("KCBP_GL_FAULT", "nolib");
    EXPECT_FALSE(backend_error(GetParam()).empty());
  }
  if (!working_) {
    if (missing_gl_allowed()) GTEST_SKIP() << why_;
    FAIL() << why_;
  }
  EXPECT_EQ(backend_error(GetParam()), "");
}

INSTANTIATE_TEST_SUITE_P(AllBackendsAllContexts, GlFaultTest, ::testing::ValuesIn(all_gl_combos()), combo_test_name);

BackendRequest auto_request(size_t work_hint) {
  BackendRequest r;
  r.backend = "auto";
  r.work_hint = work_hint;
  return r;
}

TEST(AutoBackend, SmallProblemGoesToTheCpuAndSaysWhy) {
  std::string log;
  auto search = make_support_search(auto_request(1000), &log);
  EXPECT_EQ(search->name(), "cpu-fast");
  EXPECT_TRUE(contains(log, "auto -> cpu")) << log;
  EXPECT_TRUE(contains(log, "below the GL threshold")) << log;
}

TEST(AutoBackend, BigProblemUsesGlOnlyOnAHardwareGpu) {
  std::string log, detail;
  auto search = make_support_search(auto_request(size_t{1} << 30), &log);
  if (gl::egl_has_hardware_device(&detail)) {
    EXPECT_EQ(search->name().rfind("gl-", 0), 0u) << log;
  } else {
    EXPECT_EQ(search->name(), "cpu-fast");
    EXPECT_TRUE(contains(log, "no hardware GPU")) << log;
  }
}

TEST(AutoBackend, SoftwareContextNamedInKcbpGlStaysOnTheCpu) {
  ScopedEnv gl("KCBP_GL", "osmesa");
  std::string log;
  auto search = make_support_search(auto_request(size_t{1} << 30), &log);
  EXPECT_EQ(search->name(), "cpu-fast");
  EXPECT_TRUE(contains(log, "renders in software")) << log;
}

TEST(AutoBackend, FailingGlFallsBackToTheCpuWithTheReason) {
  ScopedEnv software("KCBP_GL_AUTO_SOFTWARE", "1");
  ScopedEnv fault("KCBP_GL_FAULT", "nolib");
  std::string log;
  auto search = make_support_search(auto_request(size_t{1} << 30), &log);
  EXPECT_EQ(search->name(), "cpu-fast");
  EXPECT_TRUE(contains(log, "GL failed")) << log;
  EXPECT_TRUE(contains(log, "KCBP_GL_FAULT=nolib")) << log;
}

TEST(AutoBackend, FallbackAnswersLikeTheReference) {
  ScopedEnv software("KCBP_GL_AUTO_SOFTWARE", "1");
  ScopedEnv fault("KCBP_GL_FAULT", "shader");
  std::string log;
  auto search = make_support_search(auto_request(size_t{1} << 30), &log);
  EXPECT_TRUE(contains(log, "auto -> cpu")) << log;
  const OwnedProblem p = integer_grid(3, 1);
  SupportResult want, got;
  make_cpu_reference_search()->search(p.view(), want);
  search->search(p.view(), got);
  EXPECT_EQ(got.index, want.index);
}

TEST(AutoBackend, SoftwareAllowedPicksTheComputeSearch) {
  ScopedEnv software("KCBP_GL_AUTO_SOFTWARE", "1");
  std::string log;
  std::unique_ptr<SupportSearch> search = make_support_search(auto_request(0), &log);
  if (search->name() == "cpu-fast" && missing_gl_allowed()) GTEST_SKIP() << log;
  EXPECT_EQ(search->name().rfind("gl-compute on ", 0), 0u) << log;
}

TEST(AutoBackend, WithoutALogTheChoiceIsPrintedOnce) {
  ::testing::internal::CaptureStderr();
  make_support_search(auto_request(7));
  make_support_search(auto_request(7));
  const std::string printed = ::testing::internal::GetCapturedStderr();
  const size_t first = printed.find("auto -> cpu");
  ASSERT_NE(first, std::string::npos) << printed;
  EXPECT_EQ(printed.find("auto -> cpu", first + 1), std::string::npos) << printed;
}

TEST(BackendNames, KcbpGlReplacesAutoContext) {
  ScopedEnv gl("KCBP_GL", "osmesa");
  BackendRequest r;
  r.backend = "gl-pingpong";
  std::string why;
  try {
    EXPECT_TRUE(contains(make_support_search(r)->name(), "on osmesa")) << "KCBP_GL=osmesa was ignored";
  } catch (const BackendError& e) {
    if (!missing_gl_allowed()) ADD_FAILURE() << e.what();
  }
}

TEST(BackendNames, UnknownNamesAreInputErrorsListingTheValidOnes) {
  BackendRequest r;
  r.backend = "gl-raytrace";
  try {
    make_support_search(r);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "gl-zbuffer, gl-pingpong, gl-compute")) << e.what();
  }
  r.backend = "gl-compute";
  r.gl = "wayland";
  EXPECT_THROW(make_support_search(r), InputError);
  ScopedEnv fault("KCBP_GL_FAULT", "sometimes");
  r.gl = "osmesa";
  EXPECT_THROW(make_support_search(r), InputError);
}

TEST(BackendNames, CpuNamesGiveTheCpuSearches) {
  BackendRequest r;
  r.backend = "cpu";
  EXPECT_EQ(make_support_search(r)->name(), "cpu-fast");
  r.backend = "cpu-reference";
  EXPECT_EQ(make_support_search(r)->name(), "cpu-reference");
}

}  // namespace
}  // namespace kcbp::test
