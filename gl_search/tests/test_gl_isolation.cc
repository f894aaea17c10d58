// A GL search must leave the caller's own GL context alone (MuJoCo renders on its thread with
// its own context): kcbp's GL runs on a thread of its own, so the caller's current context and
// its state survive a search made from that very thread.
#include <gtest/gtest.h>

#include <glad/gl.h>

#include "gl/gl_context.h"
#include "gl_test_contexts.h"
#include "support_problems.h"

namespace kcbp::test {
namespace {

class GlIsolation : public ::testing::TestWithParam<std::string> {};

TEST_P(GlIsolation, SearchLeavesTheCallersContextCurrentAndUntouched) {
  auto own = gl::open_context(gl::parse_context_kind(GetParam()));  // current on this thread, as MuJoCo's would be
  if (!own.ok()) {
    if (missing_gl_allowed()) GTEST_SKIP() << own.error();
    FAIL() << own.error();
  }
  const GladGLContext& gl = own.value()->gl();
  gl.ClearColor(0.25f, 0.5f, 0.75f, 1.0f);
  for (const std::string& backend : gl_backends()) {
    KCBP_GL_SEARCH_OR_RETURN(search, (GlCombo{backend, GetParam()}));
    SupportResult want, got;
    const OwnedProblem p = gaussian_cloud(5000, 26, 3);
    make_cpu_reference_search()->search(p.view(), want);
    search->search(p.view(), got);
    EXPECT_EQ(got.index, want.index) << backend;
    GLfloat clear[4] = {};
    gl.GetFloatv(GL_COLOR_CLEAR_VALUE, clear);
    EXPECT_EQ(clear[0], 0.25f) << backend << " changed the caller's context";
    EXPECT_EQ(clear[2], 0.75f) << backend << " changed the caller's context";
    EXPECT_EQ(gl.GetError(), GLenum(GL_NO_ERROR)) << backend;
  }
}

INSTANTIATE_TEST_SUITE_P(EveryContext, GlIsolation, ::testing::ValuesIn(gl_contexts()),
                         context_test_name);

}  // namespace
}  // namespace kcbp::test
