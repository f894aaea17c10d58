// libFuzzer: half-space intersection on plane sets that surround the origin, with near-parallel,
// duplicated and concurrent planes made from the bytes (the shapes that broke the dual mapping:
// two planes 7e-5 rad apart meeting a third in a shallow wedge, a sliver face with corners 2e-9
// of the scale apart, a plane and its copy turned by 1e-11, copies turned by 1e-9 to 1e-6 that
// left the dual's facet vertices too ill-conditioned to assemble). The origin is strictly inside
// every plane and the equal-area normals always bound, so the intersection must succeed: vertices
// inside every plane, and the volume of the hull of all triple-plane vertices (the O(k^4) oracle).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <glm/geometric.hpp>

#include "kcbp/error.h"
#include "kcbp/halfspace.h"
#include "kcbp/hull.h"
#include "kcbp/sphere_partition.h"

namespace {

struct Bytes {
  const uint8_t* data;
  size_t size;
  uint8_t next() {
    if (size == 0) return 0;
    --size;
    return *data++;
  }
  double unit() { return next() / 255.0; }  // [0, 1]
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  Bytes in{data, size};
  const int k = 4 + in.next() % 21;  // 4..24 equal-area normals: the oracle is O(k^4)
  kcbp::Polytope p;
  p.normals = kcbp::equal_area_normals(k);
  for (int i = 0; i < k; ++i) p.offsets.push_back(0.5 + in.unit());
  // Extra planes, each a copy of an earlier one turned by 1e-13 to 0.1 rad (or not at all) about a
  // byte-chosen axis, with its offset nudged by as little: near-parallel pairs and wedges.
  const int extra = in.next() % 9;
  for (int e = 0; e < extra && p.normals.size() < 32; ++e) {
    const size_t from = in.next() % p.normals.size();
    const int exponent = in.next() % 13;  // 0: an exact duplicate; else |angle| in [10^-(exponent+1), 10^-exponent]
    const uint8_t u = in.next();
    const double angle = exponent == 0 ? 0.0 : std::pow(10.0, -exponent - (u & 0x7f) / 127.0) * (u & 0x80 ? -1 : 1);
    glm::dvec3 axis(in.unit() - 0.5, in.unit() - 0.5, in.unit() - 0.5);
    if (!(glm::length(axis) > 1e-3)) axis = glm::dvec3(0, 0, 1);
    axis = glm::normalize(axis);
    const glm::dvec3 n = p.normals[from];
    const glm::dvec3 turned = n * std::cos(angle) + glm::cross(axis, n) * std::sin(angle) + axis * glm::dot(axis, n) * (1 - std::cos(angle));
    p.normals.push_back(glm::normalize(turned));
    p.offsets.push_back(p.offsets[from] * (1 + (exponent == 0 ? 0.0 : std::pow(10.0, -exponent)) * (in.unit() - 0.5)));
  }
  const std::vector<glm::dvec3> normals = p.normals;
  const std::vector<double> offsets = p.offsets;
  try {
    kcbp::intersect_halfspaces(p, glm::dvec3(0.0));
  } catch (const kcbp::InputError&) {
    __builtin_trap();  // bounded, the origin inside by 0.5: no reason to fail
  }
  double scale = 0;
  for (const auto& v : p.vertices) scale = std::max(scale, glm::length(v));
  for (const auto& v : p.vertices)
    for (size_t i = 0; i < normals.size(); ++i)
      if (glm::dot(normals[i], v) > offsets[i] + 1e-6 * scale) __builtin_trap();  // a vertex outside a plane
  const double oracle = kcbp::exact_hull(kcbp::enumerate_vertices(normals, offsets, 1e-9 * scale)).volume;
  // Within 1e-5: a retried assembly merges vertices up to 1e-7 of the scale apart, which moves
  // the volume by a few times that over the polytope's aspect (found: 1.1e-6 with two planes 1e-8
  // rad apart on a box-like set).
  if (!(std::fabs(p.volume - oracle) <= 1e-5 * oracle)) __builtin_trap();
  return 0;
}
