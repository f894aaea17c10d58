// Host side of the ping-pong search (shaders/fullscreen.vert, pingpong.frag).
#include <algorithm>
#include <cmath>
#include <iterator>

#include "gl/gl_objects.h"
#include "gl/shader_program.h"
#include "kcbp/error.h"
#include "search/technique.h"

namespace kcbp::gl {
namespace {

constexpr const char* kName = "gl-pingpong";
constexpr int kLaneWidth = 256;  // lanes per row of the state textures
// Lanes to aim for: enough fragments to fill a GPU; on llvmpipe a few 64x64 tiles per core.
constexpr size_t kTargetLanesHardware = size_t{1} << 18;
constexpr size_t kTargetLanesSoftware = size_t{1} << 13;
constexpr size_t kMinSlotsPerLane = 16;  // below this a lane's state traffic outweighs its work

class PingPongTechnique final : public SearchTechnique {
 public:
  explicit PingPongTechnique(const GlContext& context)
      : gl_(context.gl()),
        software_(context.is_software()),
        program_(gl_, {{GL_VERTEX_SHADER, "fullscreen.vert"}, {GL_FRAGMENT_SHADER, "pingpong.frag"}}, "330 core", kName),
        vertex_array_(gl_, new_vertex_array(gl_)),
        slots_(gl_),
        normals_(gl_),
        groups_(gl_),
        framebuffer_{GlFramebuffer(gl_, new_framebuffer(gl_)), GlFramebuffer(gl_, new_framebuffer(gl_))},
        best_{GlTexture(gl_, new_texture(gl_)), GlTexture(gl_, new_texture(gl_))},
        slot_{GlTexture(gl_, new_texture(gl_)), GlTexture(gl_, new_texture(gl_))} {
    // The thesis streams as many points per pass as one uniform block holds.
    batch_ = std::max<GLint>(1024, gl_integer(gl_, GL_MAX_UNIFORM_BLOCK_SIZE) / GLint(sizeof(gl_layout::Slot)));
    for (const char* name : {"u_slots", "u_groups", "u_normals", "u_prev_best", "u_prev_slot", "u_width", "u_lanes",
                             "u_lanes_per_cell", "u_num_normals", "u_pass_begin", "u_pass_count"})
      uniforms_.push_back(program_.uniform(name));
  }

  void estimate(const PackedProblem& pr, std::vector<CellEstimate>& out) override {
    const size_t cells = pr.num_groups * pr.num_normals;
    const size_t target = software_ ? kTargetLanesSoftware : kTargetLanesHardware;
    const size_t by_work = std::max<size_t>(1, std::min<size_t>(pr.max_group_size, batch_) / kMinSlotsPerLane);
    const size_t per_cell = std::clamp<size_t>((target + cells - 1) / cells, 1, by_work);
    const size_t lanes = cells * per_cell;
    const int width = static_cast<int>(std::min<size_t>(lanes, kLaneWidth));
    const size_t height = (lanes + width - 1) / width;
    const size_t max_buffer = static_cast<size_t>(gl_integer(gl_, GL_MAX_TEXTURE_BUFFER_SIZE));
    if (height > static_cast<size_t>(gl_integer(gl_, GL_MAX_TEXTURE_SIZE)) || lanes > size_t{1} << 31)
      throw BackendError(std::string(kName) + ": " + std::to_string(cells) + " cells do not fit in GL_MAX_TEXTURE_SIZE rows");
    if (pr.slots.size() > max_buffer || pr.groups.size() > max_buffer || pr.normals.size() > max_buffer)
      throw BackendError(std::string(kName) + ": " + std::to_string(pr.slots.size()) + " slots exceed GL_MAX_TEXTURE_BUFFER_SIZE " +
                         std::to_string(max_buffer));
    resize_state(width, static_cast<int>(height));

    slots_.upload(gl_, pr.slots.data(), pr.slots.size() * sizeof(gl_layout::Slot), GL_RGBA32F);
    normals_.upload(gl_, pr.normals.data(), pr.normals.size() * sizeof(gl_layout::vec4), GL_RGBA32F);
    groups_.upload(gl_, pr.groups.data(), pr.groups.size() * sizeof(gl_layout::GroupRange), GL_RGBA32UI);

    // The first pass reads state 0: nothing seen yet.
    gl_.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_[0].id());
    const GLfloat empty_best[4] = {-INFINITY, -INFINITY, 0, 0};
    const GLuint no_slot[4] = {gl_layout::kInvalidSlot, 0, 0, 0};
    gl_.ClearBufferfv(GL_COLOR, 0, empty_best);
    gl_.ClearBufferuiv(GL_COLOR, 1, no_slot);

    gl_.UseProgram(program_.id());
    const GLint values[] = {0, 1, 2, 3, 4, width, GLint(lanes), GLint(per_cell), GLint(pr.num_normals)};
    for (size_t i = 0; i < std::size(values); ++i) gl_.Uniform1i(uniforms_[i], values[i]);
    gl_.Uniform1i(uniforms_[10], batch_);
    bind_buffer_texture(0, slots_.texture.id());
    bind_buffer_texture(1, groups_.texture.id());
    bind_buffer_texture(2, normals_.texture.id());
    gl_.BindVertexArray(vertex_array_.id());
    gl_.Viewport(0, 0, width, static_cast<GLsizei>(height));
    const size_t passes = (pr.max_group_size + batch_ - 1) / batch_;
    int read = 0;
    for (size_t pass = 0; pass < passes; ++pass, read = 1 - read) {
      gl_.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_[1 - read].id());
      gl_.ActiveTexture(GL_TEXTURE3);
      gl_.BindTexture(GL_TEXTURE_2D, best_[read].id());
      gl_.ActiveTexture(GL_TEXTURE4);
      gl_.BindTexture(GL_TEXTURE_2D, slot_[read].id());
      gl_.Uniform1i(uniforms_[9], static_cast<GLint>(pass * batch_));
      gl_.DrawArrays(GL_TRIANGLES, 0, 3);
    }
    // Unbind the state textures before reading: the last written pair is framebuffer_[read].
    gl_.ActiveTexture(GL_TEXTURE3);
    gl_.BindTexture(GL_TEXTURE_2D, 0);
    gl_.ActiveTexture(GL_TEXTURE4);
    gl_.BindTexture(GL_TEXTURE_2D, 0);

    const size_t pixels = static_cast<size_t>(width) * height;
    std::vector<GLfloat> best(2 * pixels);
    std::vector<GLuint> slot(pixels);
    gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_[read].id());
    gl_.ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl_.ReadPixels(0, 0, width, static_cast<GLsizei>(height), GL_RG, GL_FLOAT, best.data());
    gl_.ReadBuffer(GL_COLOR_ATTACHMENT1);
    gl_.ReadPixels(0, 0, width, static_cast<GLsizei>(height), GL_RED_INTEGER, GL_UNSIGNED_INT, slot.data());
    gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);

    std::vector<gl_layout::TopTwo> lane_state(lanes);
    for (size_t l = 0; l < lanes; ++l) lane_state[l] = {best[2 * l], best[2 * l + 1], slot[l], 0};
    out = merge_lanes(lane_state.data(), cells, per_cell);
  }

 private:
  void bind_buffer_texture(int unit, GLuint texture) {
    gl_.ActiveTexture(GL_TEXTURE0 + unit);
    gl_.BindTexture(GL_TEXTURE_BUFFER, texture);
  }

  void resize_state(int width, int height) {
    if (width == width_ && height == height_) return;
    for (int i = 0; i < 2; ++i) {
      allocate_texture_2d(gl_, best_[i].id(), GL_RG32F, GL_RG, GL_FLOAT, width, height);
      allocate_texture_2d(gl_, slot_[i].id(), GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, width, height);
      gl_.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_[i].id());
      gl_.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, best_[i].id(), 0);
      gl_.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, slot_[i].id(), 0);
      const GLenum draw[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
      gl_.DrawBuffers(2, draw);
      if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw BackendError(std::string(kName) + ": an RG32F + R32UI framebuffer is not complete on this driver");
    }
    gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
    width_ = width, height_ = height;
  }

  const GladGLContext& gl_;
  bool software_;
  ShaderProgram program_;
  GlVertexArray vertex_array_;
  TextureBuffer slots_, normals_, groups_;
  GlFramebuffer framebuffer_[2];
  GlTexture best_[2], slot_[2];
  int width_ = 0, height_ = 0;
  GLint batch_ = 0;
  std::vector<GLint> uniforms_;
};

std::unique_ptr<SearchTechnique> make(const GlContext& context) { return std::make_unique<PingPongTechnique>(context); }

}  // namespace

const TechniqueInfo& pingpong_technique() {
  static const TechniqueInfo info{kName, 33, FloatErrorModel{8.0, 0.0}, make};
  return info;
}

}  // namespace kcbp::gl
