// shaders/gpu_layout.h is read by C++ and by GLSL: the offsets and strides the driver assigns
// (std430 storage blocks, std140 uniform block) must be the ones C++ uses, on every context.
// Also pins the vec3 trap that the header's rules avoid.
#include <gtest/gtest.h>

#include <cstddef>
#include <map>

#include <glad/gl.h>
#include <glm/vec3.hpp>

#include "gl/gl_worker.h"
#include "gl/shader_sources.h"
#include "gl_test_contexts.h"
#include "gpu_layout.h"
#include "kcbp/error.h"

namespace kcbp::test {
namespace {

using namespace gl_layout;

TEST(GpuLayoutCpp, StructsHaveTheStd430SizesAndOffsets) {
  EXPECT_EQ(sizeof(Slot), 16u);
  EXPECT_EQ(offsetof(GroupRange, begin), 0u);
  EXPECT_EQ(offsetof(GroupRange, end), 4u);
  EXPECT_EQ(offsetof(GroupRange, depth_scale), 8u);
  EXPECT_EQ(offsetof(TopTwo, best), 0u);
  EXPECT_EQ(offsetof(TopTwo, second), 4u);
  EXPECT_EQ(offsetof(TopTwo, slot), 8u);
  EXPECT_EQ(offsetof(ReduceParams, total_workgroups), 20u);
  EXPECT_EQ(sizeof(glm::vec3), 12u);  // why the header never uses vec3: GLSL's is 16-aligned
}

// Everything the driver says about one buffer variable.
struct Member {
  GLint offset = -1, array_stride = -1, top_level_stride = -1;
};

const char* kProbe = R"(
layout(local_size_x = 1) in;
layout(std430, binding = 0) buffer Slots { Slot slots[]; };
layout(std430, binding = 1) buffer Groups { GroupRange groups[]; };
layout(std430, binding = 2) buffer Partials { TopTwo partials[]; };
layout(std430, binding = 3) buffer Vec3Trap { vec3 trap_vectors[4]; float trap_after; };
struct Vec3Float { vec3 v; float f; };
layout(std430, binding = 4) buffer Vec3Packs { Vec3Float packs[]; };
layout(std140, binding = 0) uniform Params { ReduceParams params; };
void main() {
  slots[0].position += vec4(1.0);
  groups[0].begin += 1u; groups[0].end += 1u; groups[0].depth_scale += 1.0;
  partials[0] = TopTwo(1.0, 2.0, 3u, params.total_workgroups + params.slots_per_slice);
  trap_vectors[1] += vec3(1.0); trap_after += 1.0;
  packs[0].v += vec3(1.0); packs[0].f += 1.0;
}
)";

class GpuLayoutGl : public ::testing::TestWithParam<std::string> {};

TEST_P(GpuLayoutGl, DriverOffsetsMatchTheHeader) {
  std::unique_ptr<gl::GlWorker> worker;
  try {
    worker = std::make_unique<gl::GlWorker>(gl::parse_context_kind(GetParam()));
  } catch (const BackendError& e) {
    if (missing_gl_allowed()) GTEST_SKIP() << "KCBP_GL_ALLOW_MISSING=1: " << e.what();
    FAIL() << e.what();
  }
  const std::map<std::string, Member> m = worker->run([](gl::GlContext& c) {
    const GladGLContext& gl = c.gl();
    std::map<std::string, Member> out;
    const std::string version = "#version 430 core\n";
    const char* parts[] = {version.c_str(), gl::shader_source("gpu_layout.h"), kProbe};
    GLuint shader = gl.CreateShader(GL_COMPUTE_SHADER);
    gl.ShaderSource(shader, 3, parts, nullptr);
    gl.CompileShader(shader);
    GLuint program = gl.CreateProgram();
    gl.AttachShader(program, shader);
    gl.LinkProgram(program);
    GLint linked = 0;
    gl.GetProgramiv(program, GL_LINK_STATUS, &linked);
    if (!linked) return out;
    const GLenum props[] = {GL_OFFSET, GL_ARRAY_STRIDE, GL_TOP_LEVEL_ARRAY_STRIDE};
    for (const char* name : {"slots[0].position", "groups[0].begin", "groups[0].end", "groups[0].depth_scale", "partials[0].best",
                             "partials[0].second", "partials[0].slot", "trap_vectors[0]", "trap_after", "packs[0].v", "packs[0].f"}) {
      const GLuint index = gl.GetProgramResourceIndex(program, GL_BUFFER_VARIABLE, name);
      if (index == GL_INVALID_INDEX) continue;
      GLint values[3] = {-1, -1, -1};
      gl.GetProgramResourceiv(program, GL_BUFFER_VARIABLE, index, 3, props, 3, nullptr, values);
      out[name] = {values[0], values[1], values[2]};
    }
    const GLuint index = gl.GetProgramResourceIndex(program, GL_UNIFORM, "params.total_workgroups");
    if (index != GL_INVALID_INDEX) {
      GLint offset = -1;
      const GLenum offset_prop = GL_OFFSET;
      gl.GetProgramResourceiv(program, GL_UNIFORM, index, 1, &offset_prop, 1, nullptr, &offset);
      out["params.total_workgroups"] = {offset, -1, -1};
    }
    gl.DeleteProgram(program);
    gl.DeleteShader(shader);
    return out;
  });
  ASSERT_FALSE(m.empty()) << "the probe shader did not link";
  auto at = [&](const char* name) {
    auto it = m.find(name);
    EXPECT_NE(it, m.end()) << name << " is not active";
    return it == m.end() ? Member{} : it->second;
  };
  EXPECT_EQ(at("slots[0].position").offset, GLint(offsetof(Slot, position)));
  EXPECT_EQ(at("slots[0].position").top_level_stride, GLint(sizeof(Slot)));
  EXPECT_EQ(at("groups[0].begin").offset, GLint(offsetof(GroupRange, begin)));
  EXPECT_EQ(at("groups[0].end").offset, GLint(offsetof(GroupRange, end)));
  EXPECT_EQ(at("groups[0].depth_scale").offset, GLint(offsetof(GroupRange, depth_scale)));
  EXPECT_EQ(at("groups[0].begin").top_level_stride, GLint(sizeof(GroupRange)));
  EXPECT_EQ(at("partials[0].best").offset, GLint(offsetof(TopTwo, best)));
  EXPECT_EQ(at("partials[0].second").offset, GLint(offsetof(TopTwo, second)));
  EXPECT_EQ(at("partials[0].slot").offset, GLint(offsetof(TopTwo, slot)));
  EXPECT_EQ(at("partials[0].best").top_level_stride, GLint(sizeof(TopTwo)));
  EXPECT_EQ(at("params.total_workgroups").offset, GLint(offsetof(ReduceParams, total_workgroups)));
  // The trap: a vec3 array strides 16 (glm::vec3 is 12), yet a float after a lone vec3 packs at 12.
  EXPECT_EQ(at("trap_vectors[0]").array_stride, 16);
  EXPECT_EQ(at("trap_after").offset, 64);
  EXPECT_EQ(at("packs[0].f").offset, 12);
  EXPECT_EQ(at("packs[0].v").top_level_stride, 16);
}

INSTANTIATE_TEST_SUITE_P(EveryContext, GpuLayoutGl, ::testing::ValuesIn(gl_contexts()),
                         context_test_name);

}  // namespace
}  // namespace kcbp::test
