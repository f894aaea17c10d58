// CPU support search: the reference definition and the fast path that must agree with it.
#include "kcbp/support_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <thread>

#include "kcbp/error.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace kcbp {
namespace {

constexpr double kEmptyOffset = -std::numeric_limits<double>::infinity();

// The one definition of the projection; every backend rounds exactly like this.
inline double project(const glm::dvec3& n, const glm::dvec3& p) { return (n.x * p.x + n.y * p.y) + n.z * p.z; }

size_t group_size(const SupportProblem& pr, size_t g) {
  return pr.members ? pr.group_begin[g + 1] - pr.group_begin[g] : pr.num_points;
}
uint32_t member(const SupportProblem& pr, size_t g, size_t i) {
  return pr.members ? pr.members[pr.group_begin[g] + i] : static_cast<uint32_t>(i);
}

void init_result(const SupportProblem& pr, SupportResult& out) {
  const size_t cells = pr.num_groups * pr.num_normals;
  out.offset.assign(cells, kEmptyOffset);
  out.index.assign(cells, SupportResult::kInvalidIndex);
}

// Better = larger, or equal and lower index. Used when merging partial results.
inline bool better(double v, uint32_t i, double best_v, uint32_t best_i) {
  return v > best_v || (v == best_v && i < best_i);
}

class ReferenceSearch final : public SupportSearch {
 public:
  std::string name() const override { return "cpu-reference"; }
  void search(const SupportProblem& pr, SupportResult& out) const override {
    validate_support_problem(pr);
    init_result(pr, out);
    for (size_t g = 0; g < pr.num_groups; ++g) {
      for (size_t j = 0; j < pr.num_normals; ++j) {
        double best = kEmptyOffset;
        uint32_t best_i = SupportResult::kInvalidIndex;
        for (size_t i = 0, n = group_size(pr, g); i < n; ++i) {
          const uint32_t p = member(pr, g, i);
          const double v = project(pr.normals[j], pr.points[p]);
          if (better(v, p, best, best_i)) best = v, best_i = p;
        }
        out.offset[g * pr.num_normals + j] = best;
        out.index[g * pr.num_normals + j] = best_i;
      }
    }
  }
};

// Scans points [begin, end) of one group for normals [j0, j0 + nj), updating best / best_i.
// Scalar version; the AVX2 version below computes the same values lane by lane.
void scan_scalar(const SupportProblem& pr, size_t g, size_t begin, size_t end, size_t j0, size_t nj,
                 double* best, uint32_t* best_i) {
  for (size_t i = begin; i < end; ++i) {
    const uint32_t p = member(pr, g, i);
    const glm::dvec3 q = pr.points[p];
    for (size_t j = 0; j < nj; ++j) {
      const double v = project(pr.normals[j0 + j], q);
      if (better(v, p, best[j], best_i[j])) best[j] = v, best_i[j] = p;
    }
  }
}

#if defined(__x86_64__)
// The normals as structure of arrays, padded with zeros to whole sweeps of scan_avx2: laid out
// once per search rather than once per group (measured: for a BVH's leaves, groups of a dozen
// points, laying them out was a third of the scan).
struct PackedNormals {
  static constexpr size_t kSweep = 16;  // 4 blocks of 4 lanes
  std::vector<double> x, y, z;
  explicit PackedNormals(const SupportProblem& pr) {
    const size_t n = (pr.num_normals + kSweep - 1) / kSweep * kSweep;
    x.assign(n, 0.0), y.assign(n, 0.0), z.assign(n, 0.0);
    for (size_t j = 0; j < pr.num_normals; ++j) x[j] = pr.normals[j].x, y[j] = pr.normals[j].y, z[j] = pr.normals[j].z;
  }
};

// Normals in blocks of 4 (one AVX register per coordinate). Points are visited in increasing
// position, so a strict > keeps the first maximum; for sorted member lists and the implicit group
// that is the lowest index. Unsorted member lists fall back to the tie-aware merge afterwards.
__attribute__((target("avx2"))) void scan_avx2(const SupportProblem& pr, const PackedNormals& normals, size_t g, size_t begin,
                                               size_t end, double* best, uint32_t* best_i) {
  constexpr size_t kLanes = 4, kBlocks = 4;  // 16 normals per sweep keeps state in registers
  const size_t nj = pr.num_normals;
  for (size_t jb = 0; jb < nj; jb += kLanes * kBlocks) {
    const size_t blocks = std::min(kBlocks, (nj - jb + kLanes - 1) / kLanes);
    __m256d vx[kBlocks], vy[kBlocks], vz[kBlocks], vbest[kBlocks], vidx[kBlocks];
    for (size_t b = 0; b < blocks; ++b) {
      const size_t j = jb + b * kLanes;  // padded: the lanes past nj hold zero normals, never read back
      vx[b] = _mm256_loadu_pd(&normals.x[j]), vy[b] = _mm256_loadu_pd(&normals.y[j]), vz[b] = _mm256_loadu_pd(&normals.z[j]);
      vbest[b] = _mm256_set1_pd(kEmptyOffset);
      vidx[b] = _mm256_set1_pd(-1.0);  // point index as a double: exact below 2^53
    }
    for (size_t i = begin; i < end; ++i) {
      const uint32_t p = member(pr, g, i);
      const glm::dvec3 q = pr.points[p];
      const __m256d px = _mm256_set1_pd(q.x), py = _mm256_set1_pd(q.y), pz = _mm256_set1_pd(q.z);
      const __m256d pi = _mm256_set1_pd(static_cast<double>(p));
      for (size_t b = 0; b < blocks; ++b) {
        // (nx * px + ny * py) + nz * pz, as project() does; no FMA (the target has none enabled).
        const __m256d v = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(vx[b], px), _mm256_mul_pd(vy[b], py)),
                                        _mm256_mul_pd(vz[b], pz));
        const __m256d gt = _mm256_cmp_pd(v, vbest[b], _CMP_GT_OQ);
        vbest[b] = _mm256_blendv_pd(vbest[b], v, gt);
        vidx[b] = _mm256_blendv_pd(vidx[b], pi, gt);
      }
    }
    for (size_t b = 0; b < blocks; ++b) {
      alignas(32) double vb[kLanes], vi[kLanes];
      _mm256_store_pd(vb, vbest[b]);
      _mm256_store_pd(vi, vidx[b]);
      for (size_t l = 0; l < kLanes; ++l) {
        const size_t j = jb + b * kLanes + l;
        if (j >= nj || vi[l] < 0) continue;
        const uint32_t idx = static_cast<uint32_t>(vi[l]);
        if (better(vb[l], idx, best[j], best_i[j])) best[j] = vb[l], best_i[j] = idx;
      }
    }
  }
}
#endif

bool has_avx2() {
#if defined(__x86_64__)
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
#else
  return false;
#endif
}

bool members_sorted(const SupportProblem& pr, size_t g) {
  if (!pr.members) return true;
  for (size_t i = pr.group_begin[g] + 1; i < pr.group_begin[g + 1]; ++i)
    if (pr.members[i] <= pr.members[i - 1]) return false;
  return true;
}

class FastSearch final : public SupportSearch {
 public:
  explicit FastSearch(unsigned threads)
      : threads_(threads ? threads : std::max(1u, std::thread::hardware_concurrency())) {}
  std::string name() const override { return "cpu-fast"; }

  void search(const SupportProblem& pr, SupportResult& out) const override {
    validate_support_problem(pr);
    init_result(pr, out);
    const size_t k = pr.num_normals;
    size_t total = 0;
    for (size_t g = 0; g < pr.num_groups; ++g) total += group_size(pr, g);
    // Work items: (group, point range). Big groups are split into chunks so threads share them;
    // each item writes a private partial result merged afterwards in item order.
    constexpr size_t kChunk = 1 << 15;
    struct Item { size_t g, begin, end; };
    std::vector<Item> items;
    for (size_t g = 0; g < pr.num_groups; ++g)
      for (size_t b = 0, n = group_size(pr, g); b < n; b += kChunk) items.push_back({g, b, std::min(n, b + kChunk)});
    const unsigned threads = total < (1u << 16) ? 1u : std::min<unsigned>(threads_, static_cast<unsigned>(items.size()));
    // Items of one group are contiguous; merge partials of split groups, write whole groups directly.
    std::vector<double> part_v(items.size() * k);
    std::vector<uint32_t> part_i(items.size() * k);
#if defined(__x86_64__)
    const bool avx2 = has_avx2();
    const std::optional<PackedNormals> packed = avx2 ? std::optional<PackedNormals>(std::in_place, pr) : std::nullopt;
#endif
    auto run = [&](size_t first, size_t step) {
      for (size_t t = first; t < items.size(); t += step) {
        const Item& it = items[t];
        double* bv = &part_v[t * k];
        uint32_t* bi = &part_i[t * k];
        std::fill(bv, bv + k, kEmptyOffset);
        std::fill(bi, bi + k, SupportResult::kInvalidIndex);
        const bool sorted = members_sorted(pr, it.g);
#if defined(__x86_64__)
        if (avx2 && sorted) {
          scan_avx2(pr, *packed, it.g, it.begin, it.end, bv, bi);
          continue;
        }
#endif
        (void)sorted;
        scan_scalar(pr, it.g, it.begin, it.end, 0, k, bv, bi);
      }
    };
    if (threads <= 1) {
      run(0, 1);
    } else {
      std::vector<std::thread> pool;
      for (unsigned t = 0; t < threads; ++t) pool.emplace_back(run, t, threads);
      for (auto& th : pool) th.join();
    }
    for (size_t t = 0; t < items.size(); ++t) {
      const size_t g = items[t].g;
      for (size_t j = 0; j < k; ++j) {
        double& v = out.offset[g * k + j];
        uint32_t& i = out.index[g * k + j];
        if (better(part_v[t * k + j], part_i[t * k + j], v, i)) v = part_v[t * k + j], i = part_i[t * k + j];
      }
    }
  }

 private:
  unsigned threads_;
};

}  // namespace

void validate_support_problem(const SupportProblem& pr) {
  if (pr.num_normals == 0 || !pr.normals) throw InputError("support search: no normals given");
  if (pr.num_points > 0 && !pr.points) throw InputError("support search: points array is null");
  if (pr.num_points >= SupportResult::kInvalidIndex) throw InputError("support search: too many points (limit 2^32 - 1)");
  if (pr.members) {
    if (!pr.group_begin) throw InputError("support search: members given without group_begin");
    if (pr.group_begin[0] != 0) throw InputError("support search: group_begin[0] must be 0");
    for (size_t g = 0; g < pr.num_groups; ++g)
      if (pr.group_begin[g + 1] < pr.group_begin[g]) throw InputError("support search: group offsets decrease at group " + std::to_string(g));
    for (size_t i = 0, n = pr.group_begin[pr.num_groups]; i < n; ++i)
      if (pr.members[i] >= pr.num_points)
        throw InputError("support search: member " + std::to_string(i) + " indexes point " + std::to_string(pr.members[i]) +
                         " of " + std::to_string(pr.num_points));
  } else if (pr.num_groups != 1) {
    throw InputError("support search: several groups need a members array");
  }
}

std::unique_ptr<SupportSearch> make_cpu_reference_search() { return std::make_unique<ReferenceSearch>(); }
std::unique_ptr<SupportSearch> make_cpu_fast_search(unsigned threads) { return std::make_unique<FastSearch>(threads); }

const SupportSearch& default_cpu_search() {
  static const FastSearch search(0);  // immutable: safe to share between threads
  return search;
}

}  // namespace kcbp
