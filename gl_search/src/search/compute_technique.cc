// Host side of the compute-shader search (shaders/support_reduce.comp).
#include <algorithm>

#include "gl/gl_objects.h"
#include "gl/shader_program.h"
#include "kcbp/error.h"
#include "search/technique.h"

namespace kcbp::gl {
namespace {

constexpr const char* kName = "gl-compute";
constexpr size_t kSlotsPerThread = 16;  // per slice: enough work per thread to hide the reduction
constexpr size_t kSlotsPerSlice = KCBP_REDUCE_THREADS * kSlotsPerThread;
constexpr GLuint kMaxDispatch = 65535;  // the minimum GL_MAX_COMPUTE_WORK_GROUP_COUNT per axis

class ComputeTechnique final : public SearchTechnique {
 public:
  explicit ComputeTechnique(const GlContext& context)
      : gl_(context.gl()),
        program_(gl_, {{GL_COMPUTE_SHADER, "support_reduce.comp"}}, "430 core", kName),
        slots_(gl_, new_buffer(gl_)),
        groups_(gl_, new_buffer(gl_)),
        normals_(gl_, new_buffer(gl_)),
        partials_(gl_, new_buffer(gl_)),
        params_(gl_, new_buffer(gl_)) {}

  void estimate(const PackedProblem& pr, std::vector<CellEstimate>& out) override {
    const size_t cells = pr.num_groups * pr.num_normals;
    gl_layout::ReduceParams params{};
    params.num_groups = static_cast<uint32_t>(pr.num_groups);
    params.num_normals = static_cast<uint32_t>(pr.num_normals);
    params.slots_per_slice = static_cast<uint32_t>(kSlotsPerSlice);
    params.slices = static_cast<uint32_t>(std::max<size_t>(1, (pr.max_group_size + kSlotsPerSlice - 1) / kSlotsPerSlice));
    params.normal_blocks = static_cast<uint32_t>((pr.num_normals + KCBP_REDUCE_NORMALS - 1) / KCBP_REDUCE_NORMALS);
    const size_t total = size_t{params.slices} * params.normal_blocks * pr.num_groups;
    const size_t partial_count = cells * params.slices;
    if (total > size_t{kMaxDispatch} * kMaxDispatch)
      throw BackendError(std::string(kName) + ": " + std::to_string(total) + " work groups exceed one dispatch");
    params.total_workgroups = static_cast<uint32_t>(total);
    const size_t max_block = static_cast<size_t>(gl_integer(gl_, GL_MAX_SHADER_STORAGE_BLOCK_SIZE));
    for (size_t bytes : {pr.slots.size() * sizeof(gl_layout::Slot), partial_count * sizeof(gl_layout::TopTwo)})
      if (bytes > max_block)
        throw BackendError(std::string(kName) + ": a " + std::to_string(bytes) + "-byte storage buffer exceeds GL_MAX_SHADER_STORAGE_BLOCK_SIZE " +
                           std::to_string(max_block));

    upload(GL_SHADER_STORAGE_BUFFER, 0, slots_, pr.slots.data(), pr.slots.size() * sizeof(gl_layout::Slot));
    upload(GL_SHADER_STORAGE_BUFFER, 1, groups_, pr.groups.data(), pr.groups.size() * sizeof(gl_layout::GroupRange));
    upload(GL_SHADER_STORAGE_BUFFER, 2, normals_, pr.normals.data(), pr.normals.size() * sizeof(gl_layout::vec4));
    upload(GL_SHADER_STORAGE_BUFFER, 3, partials_, nullptr, partial_count * sizeof(gl_layout::TopTwo));
    upload(GL_UNIFORM_BUFFER, 0, params_, &params, sizeof params);

    gl_.UseProgram(program_.id());
    const GLuint x = static_cast<GLuint>(std::min<size_t>(total, kMaxDispatch));
    const GLuint y = static_cast<GLuint>((total + x - 1) / x);
    gl_.DispatchCompute(x, y, 1);
    gl_.MemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);

    std::vector<gl_layout::TopTwo> partials(partial_count);
    gl_.BindBuffer(GL_SHADER_STORAGE_BUFFER, partials_.id());
    gl_.GetBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, partial_count * sizeof(gl_layout::TopTwo), partials.data());
    out = merge_lanes(partials.data(), cells, params.slices);
  }

 private:
  void upload(GLenum target, GLuint binding, const GlBuffer& buffer, const void* data, size_t bytes) {
    gl_.BindBuffer(target, buffer.id());
    gl_.BufferData(target, static_cast<GLsizeiptr>(std::max<size_t>(bytes, 16)), data, data ? GL_STATIC_DRAW : GL_DYNAMIC_READ);
    gl_.BindBufferBase(target, binding, buffer.id());
  }

  const GladGLContext& gl_;
  ShaderProgram program_;
  GlBuffer slots_, groups_, normals_, partials_, params_;
};

std::unique_ptr<SearchTechnique> make(const GlContext& context) { return std::make_unique<ComputeTechnique>(context); }

}  // namespace

const TechniqueInfo& compute_technique() {
  static const TechniqueInfo info{kName, 43, FloatErrorModel{8.0, 0.0}, make};
  return info;
}

}  // namespace kcbp::gl
