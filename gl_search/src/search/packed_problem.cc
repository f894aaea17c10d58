#include "search/packed_problem.h"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>

#include "kcbp/error.h"

namespace kcbp::gl {
namespace {

constexpr double kFloatEps = 0x1p-24;   // unit roundoff of float
constexpr double kDoubleEps = 0x1p-53;  // unit roundoff of double
// Three roundings in (n.x p.x + n.y p.y) + n.z p.z; 4 leaves room for the sum's conversion.
constexpr double kDoubleUlpsOfTerms = 4.0;
// Covers flushed float denormals (each below 2^-126) whatever the scale of the data.
constexpr double kAbsoluteSlack = 1e-30;
// Beyond this a float projection could overflow: leave such groups to the CPU.
constexpr double kFloatSafeMagnitude = 1e30;
constexpr size_t kMaxSlots = size_t{1} << 31;   // slot indices are GLSL ints in places
constexpr size_t kMaxGroups = size_t{1} << 24;  // group ids travel as exact floats

size_t group_size(const SupportProblem& pr, size_t g) { return pr.members ? pr.group_begin[g + 1] - pr.group_begin[g] : pr.num_points; }
uint32_t member(const SupportProblem& pr, size_t g, size_t i) {
  return pr.members ? pr.members[pr.group_begin[g] + i] : static_cast<uint32_t>(i);
}
bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

PackedProblem pack_problem(const SupportProblem& pr, const FloatErrorModel& model) {
  PackedProblem out;
  const size_t G = pr.num_groups, k = pr.num_normals;
  out.num_groups = G;
  out.num_normals = k;
  if (G >= kMaxGroups) throw BackendError("GL search: " + std::to_string(G) + " groups exceed the GPU layout's limit of 2^24");
  size_t total = 0;
  for (size_t g = 0; g < G; ++g) total += group_size(pr, g);
  if (total >= kMaxSlots) throw BackendError("GL search: " + std::to_string(total) + " group members exceed the GPU layout's limit of 2^31");

  bool normals_finite = true;
  out.normals.resize(k);
  for (size_t j = 0; j < k; ++j) {
    const glm::dvec3& n = pr.normals[j];
    normals_finite = normals_finite && finite(n) && std::max({std::fabs(n.x), std::fabs(n.y), std::fabs(n.z)}) < kFloatSafeMagnitude;
    out.normals[j] = normals_finite ? gl_layout::vec4(float(n.x), float(n.y), float(n.z), 0.f) : gl_layout::vec4(0.f);
  }

  out.slots.resize(total);
  out.slot_point.resize(total);
  out.groups.resize(G);
  out.depth_range.assign(G, 0.0);
  out.tie_bound.assign(G * k, 0.0);
  out.decide_on_cpu.assign(G, normals_finite ? 0 : 1);
  size_t slot = 0;
  for (size_t g = 0; g < G; ++g) {
    const size_t n = group_size(pr, g);
    out.max_group_size = std::max(out.max_group_size, n);
    gl_layout::GroupRange& range = out.groups[g];
    range.begin = static_cast<uint32_t>(slot);
    range.end = static_cast<uint32_t>(slot + n);
    range.unused = 0;
    // The centre of the bounding box: centred floats lose the least where the cloud is far away.
    // One branch-free pass (random data mispredicts every compare-and-branch): the box, and a sum
    // of p * 0 that is NaN exactly when some coordinate is infinite or NaN.
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY}, poison = 0.0;
    for (size_t i = 0; i < n; ++i) {
      const glm::dvec3& p = pr.points[member(pr, g, i)];
      for (int a = 0; a < 3; ++a) {
        lo[a] = p[a] < lo[a] ? p[a] : lo[a];
        hi[a] = p[a] > hi[a] ? p[a] : hi[a];
        poison += p[a] * 0.0;
      }
    }
    bool ok = out.decide_on_cpu[g] == 0 && poison == 0.0;
    glm::dvec3 centre(0.0), q_max(0.0), abs_max(0.0);
    if (n && ok)
      for (int a = 0; a < 3; ++a) {
        centre[a] = 0.5 * lo[a] + 0.5 * hi[a];
        // Rounding is monotone, so the largest |fl(p - centre)| is at the box's faces.
        q_max[a] = std::max(hi[a] - centre[a], centre[a] - lo[a]);
        abs_max[a] = std::max(std::fabs(lo[a]), std::fabs(hi[a]));
      }
    // Bounds per normal, then the group's depth range.
    double range_l = 0.0;
    for (size_t j = 0; j < k && ok; ++j) {
      const glm::dvec3 a = glm::abs(pr.normals[j]);
      const double terms = a.x * q_max.x + a.y * q_max.y + a.z * q_max.z;
      range_l = std::max(range_l, terms);
      ok = terms < kFloatSafeMagnitude;
    }
    range_l = range_l * 1.001 + kAbsoluteSlack;  // strictly inside: depths stay below the cleared 1.0
    for (size_t j = 0; j < k && ok; ++j) {
      const glm::dvec3 a = glm::abs(pr.normals[j]);
      const double terms = a.x * q_max.x + a.y * q_max.y + a.z * q_max.z;
      const double raw = a.x * abs_max.x + a.y * abs_max.y + a.z * abs_max.z;
      const double e_f = kFloatEps * (model.ulps_of_terms * terms + model.ulps_of_range * range_l);
      const double e_d = kDoubleEps * kDoubleUlpsOfTerms * raw;
      // The 1.01 absorbs the rounding of this very computation.
      out.tie_bound[g * k + j] = 2.0 * (e_f + e_d) * 1.01 + kAbsoluteSlack;
    }
    out.decide_on_cpu[g] = ok ? 0 : 1;
    out.depth_range[g] = range_l;
    range.depth_scale = float(1.0 / range_l);
    for (size_t i = 0; i < n; ++i, ++slot) {
      const uint32_t p = member(pr, g, i);
      out.slot_point[slot] = p;
      const glm::dvec3 q = ok ? pr.points[p] - centre : glm::dvec3(0.0);
      out.slots[slot].position = gl_layout::vec4(float(q.x), float(q.y), float(q.z), float(g));
    }
  }
  return out;
}

}  // namespace kcbp::gl
