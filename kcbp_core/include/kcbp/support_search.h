// Support search: for every normal n_j and every group of points G_g, the largest n_j . p over
// p in G_g and the index of the point that attains it. The CPU reference defines the answer;
// every other backend (the fast CPU path, the OpenGL passes in gl_search/) must return the same
// indices and offsets bit for bit.
//
// The dot product is evaluated in double as (n.x * p.x + n.y * p.y) + n.z * p.z, with no FMA
// contraction (the build passes -ffp-contract=off); among equal maxima the lowest point index wins.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace kcbp {

struct SupportProblem {
  const glm::dvec3* points = nullptr;   // (n) all points; the groups index into them
  size_t num_points = 0;
  // Groups: group g is members[group_begin[g] .. group_begin[g + 1]). With members == nullptr
  // there is one group holding every point in order (group_begin is then ignored).
  const uint32_t* members = nullptr;    // (sum of group sizes) point indices
  const uint32_t* group_begin = nullptr;  // (G + 1) offsets into members
  size_t num_groups = 1;
  const glm::dvec3* normals = nullptr;  // (k) search directions, the same for every group
  size_t num_normals = 0;
};

struct SupportResult {
  std::vector<double> offset;    // (G x k) row-major: offset[g * k + j]; -inf for an empty group
  std::vector<uint32_t> index;   // (G x k) the point index attaining it; kInvalidIndex for an empty group
  static constexpr uint32_t kInvalidIndex = 0xffffffffu;
};

class SupportSearch {
 public:
  virtual ~SupportSearch() = default;
  virtual std::string name() const = 0;
  // Throws InputError on a malformed problem; never returns a partial result.
  virtual void search(const SupportProblem& in_problem, SupportResult& out_result) const = 0;
};

// The definition: a plain double loop, lowest index first. Single-threaded, no SIMD.
std::unique_ptr<SupportSearch> make_cpu_reference_search();
// Blocked, vectorised (AVX2 where the CPU has it) and multi-threaded; the same answers as the
// reference. threads = 0 uses every hardware thread.
std::unique_ptr<SupportSearch> make_cpu_fast_search(unsigned threads = 0);
// One process-wide fast CPU search (every hardware thread), for callers given no search.
const SupportSearch& default_cpu_search();

// Checks a problem's shape (null arrays, group offsets out of range, indices past the points).
void validate_support_problem(const SupportProblem& problem);

}  // namespace kcbp
