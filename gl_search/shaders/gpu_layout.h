// The buffer layout shared by the host (C++) and every shader (GLSL). The host includes this file;
// shader_program.cc pastes it after each shader's #version line, so both sides read one text.
// Rules that keep C++ and std430 / std140 in agreement (tests/test_gl_layout.cc checks them
// against the driver's own offsets):
// - only 4-byte scalars and vec4, never vec3: a vec3 is 16-aligned in std430 but 12 bytes in C++;
// - every struct is a multiple of 16 bytes, so array strides are equal in std140 and std430.
#ifndef KCBP_GPU_LAYOUT_H
#define KCBP_GPU_LAYOUT_H

// Compute work-group shape: threads per group and normals handled by one group.
#define KCBP_REDUCE_THREADS 128
#define KCBP_REDUCE_NORMALS 8

#ifdef __cplusplus
#include <cstdint>
#include <glm/vec4.hpp>
namespace kcbp::gl_layout {
using uint = uint32_t;
using vec4 = glm::vec4;
#define KCBP_CONST(type, name, value) constexpr type name = value
#else
#define KCBP_CONST(type, name, value) const type name = value
#endif

// No slot: an empty group's result.
KCBP_CONST(uint, kInvalidSlot, 0xffffffffu);

// One member of one group. xyz: the point minus its group's centre, rounded to float (centring
// keeps far-off clouds precise); w: the group id as a float (exact below 2^24 groups).
struct Slot {
  vec4 position;
};

// Group g owns slots [begin, end). depth_scale = 1 / L with |projection| < L for the group: the
// depth search maps a projection f to depth -f * depth_scale in [-1, 1].
struct GroupRange {
  uint begin;
  uint end;
  float depth_scale;
  uint unused;
};

// A running maximum of one (group, normal) cell, or of one part of it: the best projection, the
// best among all other slots (for the exactness check) and the slot attaining the best.
struct TopTwo {
  float best;
  float second;
  uint slot;
  uint unused;
};

// Parameters of one compute dispatch (std140 uniform block).
struct ReduceParams {
  uint num_groups;
  uint num_normals;
  uint slices;           // work groups per (group, normal block), each over slots_per_slice slots
  uint slots_per_slice;
  uint normal_blocks;    // ceil(num_normals / KCBP_REDUCE_NORMALS)
  uint total_workgroups; // num_groups * normal_blocks * slices
  uint unused0;
  uint unused1;
};

#ifdef __cplusplus
static_assert(sizeof(Slot) == 16 && sizeof(GroupRange) == 16 && sizeof(TopTwo) == 16 && sizeof(ReduceParams) == 32,
              "gpu_layout.h structs must match std430 sizes");
}  // namespace kcbp::gl_layout
#endif
#endif  // KCBP_GPU_LAYOUT_H
