// Owning handles for GL objects, deleted on the GL thread when their technique goes. Each holds
// the glad context it was made with.
#pragma once
#include <glad/gl.h>

#include <string>

namespace kcbp::gl {

template <void (*Delete)(const GladGLContext&, GLuint)>
class GlObject {
 public:
  GlObject(const GladGLContext& gl, GLuint id) : gl_(&gl), id_(id) {}
  ~GlObject() {
    if (id_) Delete(*gl_, id_);
  }
  GlObject(const GlObject&) = delete;
  GlObject& operator=(const GlObject&) = delete;
  GLuint id() const { return id_; }

 private:
  const GladGLContext* gl_;
  GLuint id_;
};

inline void delete_buffer(const GladGLContext& gl, GLuint id) { gl.DeleteBuffers(1, &id); }
inline void delete_texture(const GladGLContext& gl, GLuint id) { gl.DeleteTextures(1, &id); }
inline void delete_framebuffer(const GladGLContext& gl, GLuint id) { gl.DeleteFramebuffers(1, &id); }
inline void delete_vertex_array(const GladGLContext& gl, GLuint id) { gl.DeleteVertexArrays(1, &id); }

using GlBuffer = GlObject<delete_buffer>;
using GlTexture = GlObject<delete_texture>;
using GlFramebuffer = GlObject<delete_framebuffer>;
using GlVertexArray = GlObject<delete_vertex_array>;

inline GLuint new_buffer(const GladGLContext& gl) { GLuint id = 0; gl.GenBuffers(1, &id); return id; }
inline GLuint new_texture(const GladGLContext& gl) { GLuint id = 0; gl.GenTextures(1, &id); return id; }
inline GLuint new_framebuffer(const GladGLContext& gl) { GLuint id = 0; gl.GenFramebuffers(1, &id); return id; }
inline GLuint new_vertex_array(const GladGLContext& gl) { GLuint id = 0; gl.GenVertexArrays(1, &id); return id; }

// A texture buffer (samplerBuffer) over a buffer object: how the GL 3.3 techniques read arrays.
struct TextureBuffer {
  explicit TextureBuffer(const GladGLContext& gl) : buffer(gl, new_buffer(gl)), texture(gl, new_texture(gl)) {}
  // Uploads bytes and (re)binds the texture view with the given internal format (GL_RGBA32F...).
  void upload(const GladGLContext& gl, const void* data, size_t bytes, GLenum internal_format) const {
    gl.BindBuffer(GL_TEXTURE_BUFFER, buffer.id());
    gl.BufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(bytes ? bytes : 16), data, GL_STATIC_DRAW);
    gl.BindTexture(GL_TEXTURE_BUFFER, texture.id());
    gl.TexBuffer(GL_TEXTURE_BUFFER, internal_format, buffer.id());
  }
  GlBuffer buffer;
  GlTexture texture;
};

// A 2D texture with nearest filtering: integer textures read 0 through texelFetch otherwise.
inline void allocate_texture_2d(const GladGLContext& gl, GLuint texture, GLenum internal_format, GLenum format, GLenum type,
                                int width, int height) {
  gl.BindTexture(GL_TEXTURE_2D, texture);
  gl.TexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internal_format), width, height, 0, format, type, nullptr);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
}

inline GLint gl_integer(const GladGLContext& gl, GLenum name) {
  GLint value = 0;
  gl.GetIntegerv(name, &value);
  return value;
}

}  // namespace kcbp::gl
