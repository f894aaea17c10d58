// The text of the files in gl_search/shaders/, embedded at build time (cmake/embed_shaders.cmake).
#pragma once

namespace kcbp::gl {

// nullptr for a name that was not embedded.
const char* shader_source(const char* file_name);

}  // namespace kcbp::gl
