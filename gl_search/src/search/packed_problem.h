// A SupportProblem in the shape the GPU reads: every group's members as float slots centred on
// the group, float normals, and for every (group, normal) cell the bound B below which the float
// answer cannot be trusted.
//
// Why B decides exactly: let f_i be the GPU's float projection of slot i and d_i the reference's
// double one. With e_f >= |f_i - n.(p_i - c)| (float rounding, depth quantisation) and
// e_d >= |d_i - n.p_i| (double rounding), any point that beats the GPU winner w in double
// (d_i > d_w, or equal with a lower index) has f_i >= f_w - 2 (e_f + e_d) = f_w - B. So when the
// best float among all other slots is below f_w - B, w is the exact answer; otherwise the cell is
// rescanned in double on the CPU (exact_resolve.h).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "gpu_layout.h"
#include "kcbp/support_search.h"

namespace kcbp::gl {

// How far a technique's float projection may stray, in units of float epsilon 2^-24.
struct FloatErrorModel {
  double ulps_of_terms;  // times sum_k |n_k| max|q_k| (q = p - centre): rounding of inputs and dot product
  double ulps_of_range;  // times the group's depth range L: quantisation of a depth in [0, 1] (zbuffer)
};

struct PackedProblem {
  size_t num_groups = 0;
  size_t num_normals = 0;
  size_t max_group_size = 0;
  std::vector<gl_layout::Slot> slots;         // (M) members of group 0, then group 1, ...
  std::vector<uint32_t> slot_point;           // (M) point index of each slot
  std::vector<gl_layout::GroupRange> groups;  // (G) slot ranges and depth scales
  std::vector<gl_layout::vec4> normals;       // (k) float normals, w = 0
  std::vector<double> depth_range;            // (G) L: every |projection| of the group is below it
  std::vector<double> tie_bound;              // (G x k) B of the comment above
  // (G) 1 where floats cannot be trusted at all (non-finite input, magnitudes near float's
  // limit); the GPU sees zeros there and the CPU decides the whole group.
  std::vector<uint8_t> decide_on_cpu;
};

// Throws BackendError when the problem exceeds what the GPU layout can index (2^31 slots, 2^24 groups).
PackedProblem pack_problem(const SupportProblem& problem, const FloatErrorModel& error_model);

}  // namespace kcbp::gl
