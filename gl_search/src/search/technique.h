// One way of finding the float maxima on the GPU. A technique is made, run and destroyed on the
// GL thread; it turns a packed problem into one CellEstimate per (group, normal) cell.
#pragma once
#include <memory>
#include <vector>

#include "gl/gl_context.h"
#include "search/exact_resolve.h"
#include "search/packed_problem.h"

namespace kcbp::gl {

class SearchTechnique {
 public:
  virtual ~SearchTechnique() = default;
  // cells[g * k + j]: the best float projection of group g on normal j, the best of every other
  // slot, and the best slot. Throws BackendError if the problem exceeds the context's limits.
  virtual void estimate(const PackedProblem& in_problem, std::vector<CellEstimate>& out_cells) = 0;
};

struct TechniqueInfo {
  const char* name;              // "gl-zbuffer", "gl-pingpong", "gl-compute"
  int min_gl_version;            // major * 10 + minor
  FloatErrorModel error_model;   // how far its float projections may stray
  std::unique_ptr<SearchTechnique> (*make)(const GlContext& context);  // compiles its shaders
};

// Thesis 2.2.1.1: one instanced draw of the points per pass into a (k x G) depth target, twice
// (the second pass skips each cell's winner to find the runner-up).
const TechniqueInfo& zbuffer_technique();
// Thesis 2.2.1.2: (max, second, argmax) per lane in two texture pairs swapped every pass, each
// pass streaming the next batch (uniform-block size) of every group's slots.
const TechniqueInfo& pingpong_technique();
// In the spirit of the thesis's CUDA reduction (2.2.2): work groups of 128 threads, each over a
// slice of one group and 8 normals, reducing in shared memory.
const TechniqueInfo& compute_technique();

}  // namespace kcbp::gl
