#include "search/exact_resolve.h"

#include <cmath>

namespace kcbp::gl {
namespace {

// The reference's projection, rounded the same way (the build disables FMA contraction).
inline double project(const glm::dvec3& n, const glm::dvec3& p) { return (n.x * p.x + n.y * p.y) + n.z * p.z; }

inline bool better(double v, uint32_t i, double best_v, uint32_t best_i) { return v > best_v || (v == best_v && i < best_i); }

// The reference's loop over one group for one normal.
void rescan(const SupportProblem& pr, size_t g, size_t j, double& out_offset, uint32_t& out_index) {
  double best = -INFINITY;
  uint32_t best_i = SupportResult::kInvalidIndex;
  const size_t n = pr.members ? pr.group_begin[g + 1] - pr.group_begin[g] : pr.num_points;
  for (size_t i = 0; i < n; ++i) {
    const uint32_t p = pr.members ? pr.members[pr.group_begin[g] + i] : static_cast<uint32_t>(i);
    const double v = project(pr.normals[j], pr.points[p]);
    if (better(v, p, best, best_i)) best = v, best_i = p;
  }
  out_offset = best;
  out_index = best_i;
}

}  // namespace

std::vector<CellEstimate> merge_lanes(const gl_layout::TopTwo* lanes, size_t cells, size_t lanes_per_cell) {
  std::vector<CellEstimate> out(cells);
  for (size_t c = 0; c < cells; ++c) {
    CellEstimate& e = out[c];
    for (size_t s = 0; s < lanes_per_cell; ++s) {
      const gl_layout::TopTwo& t = lanes[c * lanes_per_cell + s];
      if (t.slot == gl_layout::kInvalidSlot) continue;  // a lane that saw no slot
      const double best = t.best, second = t.second;
      const bool wins = e.slot == gl_layout::kInvalidSlot || best > e.best || (best == e.best && t.slot < e.slot);
      if (wins) {
        e.second = std::fmax(std::fmax(e.second, second), e.slot == gl_layout::kInvalidSlot ? -INFINITY : e.best);
        e.best = best;
        e.slot = t.slot;
      } else {
        e.second = std::fmax(std::fmax(e.second, second), best);
      }
    }
  }
  return out;
}

void resolve_cells(const SupportProblem& pr, const PackedProblem& packed, const std::vector<CellEstimate>& cells,
                   SupportResult& out, GlSearchStats& stats) {
  const size_t G = packed.num_groups, k = packed.num_normals;
  out.offset.assign(G * k, -INFINITY);
  out.index.assign(G * k, SupportResult::kInvalidIndex);
  stats.cells = G * k;
  stats.certain = stats.rescanned = stats.cpu_groups = 0;
  for (size_t g = 0; g < G; ++g) {
    const gl_layout::GroupRange& range = packed.groups[g];
    if (packed.decide_on_cpu[g]) ++stats.cpu_groups;
    for (size_t j = 0; j < k; ++j) {
      const size_t c = g * k + j;
      if (range.begin == range.end) continue;  // empty group: -inf and no index, as the reference
      const CellEstimate& e = cells[c];
      // NaN-safe: anything but a clear gap (including a missing or out-of-range slot) rescans.
      const bool certain = !packed.decide_on_cpu[g] && e.slot >= range.begin && e.slot < range.end &&
                           e.second < e.best - packed.tie_bound[c];
      if (certain) {
        const uint32_t p = packed.slot_point[e.slot];
        out.index[c] = p;
        out.offset[c] = project(pr.normals[j], pr.points[p]);
        ++stats.certain;
      } else {
        rescan(pr, g, j, out.offset[c], out.index[c]);
        ++stats.rescanned;
      }
    }
  }
}

}  // namespace kcbp::gl
