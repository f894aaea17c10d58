// libFuzzer: raw doubles (NaN, inf, 1e30, 1e-30, duplicates, coplanar and collinear sets) as a
// point set, with options from the first bytes, through to a k-CBP that must contain every point.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "kcbp/build.h"
#include "kcbp/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 4) return 0;
  kcbp::BuildOptions options;
  options.k = static_cast<int>(data[0]) * 4 + static_cast<int>(data[1] % 4);  // 0..1023: invalid ones must be rejected
  options.grid = data[2] % 40;                                                   // 0 is invalid
  options.keep = static_cast<int>(data[3] % 12) - 1;
  options.refine_iterations = 10;
  data += 4, size -= 4;
  std::vector<glm::dvec3> points(size / 24);
  if (!points.empty()) std::memcpy(points.data(), data, points.size() * 24);
  // A NaN first coordinate switches to small byte patterns as coordinates on a coarse lattice
  // instead: lots of exact ties and flat sets (and no NaN, which would stop at the input check).
  if (!points.empty() && std::isnan(points[0].x)) {
    points.clear();
    for (size_t i = 0; i < size / 3 && i < 4096; ++i) points.emplace_back(data[3 * i] % 5, data[3 * i + 1] % 3, data[3 * i + 2] % 2);
  }
  try {
    const kcbp::BuildResult r = kcbp::build_kcbp(points, options, "fuzz");
    const kcbp::Polytope& p = r.polytope;
    if (!(p.volume > 0) || p.vertices.size() < 4) __builtin_trap();
    double scale = 0;
    for (const auto& v : p.vertices) scale = std::max({scale, std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
    for (const auto& v : p.vertices)
      for (size_t j = 0; j < p.normals.size(); ++j)
        if (glm::dot(p.normals[j], v) > p.offsets[j] + 1e-6 * scale) __builtin_trap();  // a vertex outside a plane
    for (const auto& q : points)
      for (size_t j = 0; j < p.normals.size(); ++j)
        if ((p.normals[j].x * q.x + p.normals[j].y * q.y) + p.normals[j].z * q.z > p.offsets[j]) __builtin_trap();
  } catch (const kcbp::InputError&) {
  }
  return 0;
}
