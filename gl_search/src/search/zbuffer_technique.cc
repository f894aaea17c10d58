// Host side of the depth-buffer search (shaders/zbuffer.vert, zbuffer.frag).
#include <algorithm>
#include <cmath>

#include "gl/gl_objects.h"
#include "gl/shader_program.h"
#include "kcbp/error.h"
#include "search/technique.h"

namespace kcbp::gl {
namespace {

constexpr const char* kName = "gl-zbuffer";
constexpr int kTargetWidth = 1024;  // cells per row; rows spread cells over rasteriser tiles

class ZBufferTechnique final : public SearchTechnique {
 public:
  explicit ZBufferTechnique(const GlContext& context)
      : gl_(context.gl()),
        program_(gl_, {{GL_VERTEX_SHADER, "zbuffer.vert"}, {GL_FRAGMENT_SHADER, "zbuffer.frag"}}, "330 core", kName),
        vertex_array_(gl_, new_vertex_array(gl_)),
        slots_(gl_, new_buffer(gl_)),
        normals_(gl_),
        groups_(gl_),
        framebuffer_{GlFramebuffer(gl_, new_framebuffer(gl_)), GlFramebuffer(gl_, new_framebuffer(gl_))},
        slot_target_{GlTexture(gl_, new_texture(gl_)), GlTexture(gl_, new_texture(gl_))},
        depth_target_{GlTexture(gl_, new_texture(gl_)), GlTexture(gl_, new_texture(gl_))} {
    gl_.BindVertexArray(vertex_array_.id());
    gl_.BindBuffer(GL_ARRAY_BUFFER, slots_.id());
    gl_.VertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, sizeof(gl_layout::Slot), nullptr);
    gl_.EnableVertexAttribArray(0);
    gl_.BindVertexArray(0);
    u_normals_ = program_.uniform("u_normals");
    u_groups_ = program_.uniform("u_groups");
    u_winner_ = program_.uniform("u_winner");
    u_skip_winner_ = program_.uniform("u_skip_winner");
    u_num_normals_ = program_.uniform("u_num_normals");
    u_width_ = program_.uniform("u_width");
    u_target_size_ = program_.uniform("u_target_size");
  }

  void estimate(const PackedProblem& pr, std::vector<CellEstimate>& out) override {
    const size_t cells = pr.num_groups * pr.num_normals;
    const int width = static_cast<int>(std::min<size_t>(cells, kTargetWidth));
    const size_t height = (cells + width - 1) / width;
    const GLint max_size = gl_integer(gl_, GL_MAX_TEXTURE_SIZE);
    if (height > static_cast<size_t>(max_size))
      throw BackendError(std::string(kName) + ": " + std::to_string(cells) + " cells need a target taller than GL_MAX_TEXTURE_SIZE " +
                         std::to_string(max_size));
    if (pr.num_normals > static_cast<size_t>(gl_integer(gl_, GL_MAX_TEXTURE_BUFFER_SIZE)) ||
        pr.num_groups > static_cast<size_t>(gl_integer(gl_, GL_MAX_TEXTURE_BUFFER_SIZE)))
      throw BackendError(std::string(kName) + ": more normals or groups than GL_MAX_TEXTURE_BUFFER_SIZE");
    resize_targets(width, static_cast<int>(height));

    gl_.BindBuffer(GL_ARRAY_BUFFER, slots_.id());
    gl_.BufferData(GL_ARRAY_BUFFER, pr.slots.size() * sizeof(gl_layout::Slot), pr.slots.data(), GL_STATIC_DRAW);
    normals_.upload(gl_, pr.normals.data(), pr.normals.size() * sizeof(gl_layout::vec4), GL_RGBA32F);
    groups_.upload(gl_, pr.groups.data(), pr.groups.size() * sizeof(gl_layout::GroupRange), GL_RGBA32UI);

    gl_.UseProgram(program_.id());
    gl_.Uniform1i(u_normals_, 0);
    gl_.Uniform1i(u_groups_, 1);
    gl_.Uniform1i(u_winner_, 2);
    gl_.Uniform1i(u_num_normals_, static_cast<GLint>(pr.num_normals));
    gl_.Uniform1i(u_width_, width);
    gl_.Uniform2f(u_target_size_, float(width), float(height));
    gl_.ActiveTexture(GL_TEXTURE0);
    gl_.BindTexture(GL_TEXTURE_BUFFER, normals_.texture.id());
    gl_.ActiveTexture(GL_TEXTURE1);
    gl_.BindTexture(GL_TEXTURE_BUFFER, groups_.texture.id());
    gl_.BindVertexArray(vertex_array_.id());
    gl_.Viewport(0, 0, width, static_cast<GLsizei>(height));
    gl_.Enable(GL_DEPTH_TEST);
    gl_.DepthFunc(GL_LESS);
    gl_.DepthMask(GL_TRUE);
    gl_.Enable(GL_DEPTH_CLAMP);  // a depth that rounds past [-1, 1] still counts (clamped, so flagged as a tie)
    // Pass 0 finds each cell's winner; pass 1 skips it (reading pass 0's slots) for the runner-up.
    for (int pass = 0; pass < 2; ++pass) {
      gl_.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_[pass].id());
      const GLuint no_slot[4] = {gl_layout::kInvalidSlot, 0, 0, 0};
      const GLfloat far_depth = 1.0f;
      gl_.ClearBufferuiv(GL_COLOR, 0, no_slot);
      gl_.ClearBufferfv(GL_DEPTH, 0, &far_depth);
      gl_.ActiveTexture(GL_TEXTURE2);
      gl_.BindTexture(GL_TEXTURE_2D, slot_target_[1 - pass].id());  // never the texture being drawn into
      gl_.Uniform1i(u_skip_winner_, pass);
      gl_.DrawArraysInstanced(GL_POINTS, 0, static_cast<GLsizei>(pr.slots.size()), static_cast<GLsizei>(pr.num_normals));
    }
    gl_.Disable(GL_DEPTH_TEST);
    gl_.Disable(GL_DEPTH_CLAMP);

    // Read back: winner slots and depths of pass 0, runner-up depths of pass 1.
    const size_t pixels = static_cast<size_t>(width) * height;
    std::vector<GLuint> slot(pixels);
    std::vector<GLfloat> depth_best(pixels), depth_second(pixels);
    gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_[0].id());
    gl_.ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl_.ReadPixels(0, 0, width, static_cast<GLsizei>(height), GL_RED_INTEGER, GL_UNSIGNED_INT, slot.data());
    gl_.ReadPixels(0, 0, width, static_cast<GLsizei>(height), GL_DEPTH_COMPONENT, GL_FLOAT, depth_best.data());
    gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_[1].id());
    gl_.ReadPixels(0, 0, width, static_cast<GLsizei>(height), GL_DEPTH_COMPONENT, GL_FLOAT, depth_second.data());
    gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);

    // depth = (1 - f * scale) / 2, so f = (1 - 2 depth) / scale; an untouched 1.0 means no point.
    out.assign(cells, CellEstimate{});
    for (size_t c = 0; c < cells; ++c) {
      const double scale = pr.groups[c / pr.num_normals].depth_scale;
      CellEstimate& e = out[c];
      e.slot = slot[c];
      if (e.slot == gl_layout::kInvalidSlot) continue;
      e.best = (1.0 - 2.0 * double(depth_best[c])) / scale;
      e.second = depth_second[c] < 1.0f ? (1.0 - 2.0 * double(depth_second[c])) / scale : -INFINITY;
    }
  }

 private:
  void resize_targets(int width, int height) {
    if (width == width_ && height == height_) return;
    for (int i = 0; i < 2; ++i) {
      allocate_texture_2d(gl_, slot_target_[i].id(), GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, width, height);
      allocate_texture_2d(gl_, depth_target_[i].id(), GL_DEPTH_COMPONENT32F, GL_DEPTH_COMPONENT, GL_FLOAT, width, height);
      gl_.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_[i].id());
      gl_.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, slot_target_[i].id(), 0);
      gl_.FramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, depth_target_[i].id(), 0);
      if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw BackendError(std::string(kName) + ": an R32UI + DEPTH_COMPONENT32F framebuffer is not complete on this driver");
    }
    gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
    width_ = width, height_ = height;
  }

  const GladGLContext& gl_;
  ShaderProgram program_;
  GlVertexArray vertex_array_;
  GlBuffer slots_;
  TextureBuffer normals_, groups_;
  GlFramebuffer framebuffer_[2];
  GlTexture slot_target_[2], depth_target_[2];
  int width_ = 0, height_ = 0;
  GLint u_normals_, u_groups_, u_winner_, u_skip_winner_, u_num_normals_, u_width_, u_target_size_;
};

std::unique_ptr<SearchTechnique> make(const GlContext& context) { return std::make_unique<ZBufferTechnique>(context); }

}  // namespace

const TechniqueInfo& zbuffer_technique() {
  // Depth adds three roundings of a value in [0, 1] scaled by the range L; 8 and 8 leave margin.
  static const TechniqueInfo info{kName, 33, FloatErrorModel{8.0, 8.0}, make};
  return info;
}

}  // namespace kcbp::gl
