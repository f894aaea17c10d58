// What a GL support search did in its last search() call: how many (group, normal) cells the
// GPU decided and how many needed the exact CPU rescan, where the time went, and on what context.
#pragma once
#include <cstddef>
#include <string>

#include "kcbp/support_search.h"

namespace kcbp {

struct GlSearchStats {
  size_t cells = 0;       // groups x normals
  size_t certain = 0;     // cells whose GPU winner the float error bound proves
  size_t rescanned = 0;   // cells decided by the CPU in double (near-ties, exact ties, cpu_groups)
  size_t cpu_groups = 0;  // groups the GPU could not take (non-finite input, float overflow risk)
  double pack_ms = 0, gpu_ms = 0, resolve_ms = 0;
  std::string context;    // e.g. "osmesa (llvmpipe (LLVM 15.0.6, 256 bits), GL 4.5)"
};

// The stats of the last search() of a GL backend; nullptr when `search` is not a GL backend.
const GlSearchStats* gl_search_stats(const SupportSearch& search);

}  // namespace kcbp
