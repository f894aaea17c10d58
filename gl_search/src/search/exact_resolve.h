// From the GPU's float estimates to the exact answer of the CPU reference: merge per-lane
// partial results into one estimate per cell, then accept the GPU winner where the bound of
// packed_problem.h proves it, and rescan the cell in double otherwise.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "gpu_layout.h"
#include "kcbp/gl_search.h"
#include "kcbp/support_search.h"
#include "search/packed_problem.h"

namespace kcbp::gl {

// One cell's float estimate: best projection, best of all other slots, the best slot.
struct CellEstimate {
  double best = -INFINITY;
  double second = -INFINITY;
  uint32_t slot = gl_layout::kInvalidSlot;
};

// lanes: (cells x lanes_per_cell) partials, lane s of cell c at c * lanes_per_cell + s.
// The merged best is the largest (lowest slot on equal values); second is the largest of
// everything else, so equal bests in two lanes leave second == best (an uncertain cell).
std::vector<CellEstimate> merge_lanes(const gl_layout::TopTwo* lanes, size_t cells, size_t lanes_per_cell);

// Fills out_result (G x k) exactly as make_cpu_reference_search() would and counts what was
// accepted and what was rescanned in io_stats.
void resolve_cells(const SupportProblem& problem, const PackedProblem& packed, const std::vector<CellEstimate>& cells,
                   SupportResult& out_result, GlSearchStats& io_stats);

}  // namespace kcbp::gl
