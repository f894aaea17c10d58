#include "kcbp/normals.h"

#include <algorithm>
#include <numeric>

#include <glm/geometric.hpp>

#include "kcbp/error.h"
#include "kcbp/sphere_partition.h"

namespace kcbp {
namespace {

constexpr double kSameDirection = 1e-12;  // 1 - cos below which two normals count as one

size_t nearest(const std::vector<glm::dvec3>& centres, const glm::dvec3& n) {
  size_t best = 0;
  double best_dot = -2.0;
  for (size_t c = 0; c < centres.size(); ++c) {
    const double d = glm::dot(centres[c], n);
    if (d > best_dot) best_dot = d, best = c;  // strict: the lowest index wins ties
  }
  return best;
}

}  // namespace

std::vector<glm::dvec3> cluster_normals(const std::vector<HullFace>& faces, int k, int keep,
                                        const KmeansOptions& options, KmeansStatus* out_status) {
  if (k < 4) throw InputError("k-means: k must be at least 4, got " + std::to_string(k));
  if (keep < 0 || keep > k) throw InputError("k-means: keep (a) must be in [0, k=" + std::to_string(k) + "], got " + std::to_string(keep));
  KmeansStatus status;

  // Kept normals: the largest faces, skipping repeats of a direction already kept.
  std::vector<size_t> by_area(faces.size());
  std::iota(by_area.begin(), by_area.end(), 0);
  std::stable_sort(by_area.begin(), by_area.end(), [&](size_t a, size_t b) { return faces[a].area > faces[b].area; });
  std::vector<glm::dvec3> kept;
  for (size_t i : by_area) {
    if (static_cast<int>(kept.size()) >= keep) break;
    const glm::dvec3 n = faces[i].normal;
    if (std::none_of(kept.begin(), kept.end(), [&](const glm::dvec3& m) { return glm::dot(m, n) > 1 - kSameDirection; }))
      kept.push_back(n);
  }
  // Free centres: the equal-area seeds, less the seed nearest each kept normal.
  std::vector<glm::dvec3> seeds = equal_area_normals(k);
  for (const auto& n : kept) seeds.erase(seeds.begin() + static_cast<long>(nearest(seeds, n)));

  std::vector<glm::dvec3> centres = kept;  // [0, kept) fixed, [kept, k) move
  centres.insert(centres.end(), seeds.begin(), seeds.end());
  const size_t first_free = kept.size();
  std::vector<size_t> label(faces.size());
  for (status.iterations = 0; status.iterations < options.max_iterations; ++status.iterations) {
    for (size_t f = 0; f < faces.size(); ++f) label[f] = nearest(centres, faces[f].normal);
    std::vector<glm::dvec3> sum(centres.size(), glm::dvec3(0.0));
    std::vector<double> weight(centres.size(), 0.0);
    for (size_t f = 0; f < faces.size(); ++f) sum[label[f]] += faces[f].area * faces[f].normal, weight[label[f]] += faces[f].area;
    double moved = 0.0;
    for (size_t c = first_free; c < centres.size(); ++c) {
      const double len = glm::length(sum[c]);
      glm::dvec3 next = centres[c];
      if (weight[c] > 0 && len > 0) {
        next = sum[c] / len;  // eq. 2-2, renormalised onto the sphere (cosine k-means)
      } else {
        // Empty cluster: move it to the face worst represented by its centre (area x (1 - cos)),
        // which is not already a centre. Deterministic: first such face wins ties.
        // The taken test costs k, so it runs only for a face that would beat the worst so far:
        // testing every face, k = 1023 on 340 points (hundreds of empty clusters) took 4.6 s under
        // ASan (0.8 s now), and one such fuzz input over 20 s on CI.
        double worst = 0.0;
        auto taken = [&](const glm::dvec3& n) {
          return std::any_of(centres.begin(), centres.end(), [&](const glm::dvec3& m) { return glm::dot(m, n) > 1 - kSameDirection; });
        };
        for (size_t f = 0; f < faces.size(); ++f) {
          const double cost = faces[f].area * (1.0 - glm::dot(centres[label[f]], faces[f].normal));
          if (cost > worst && !taken(faces[f].normal)) worst = cost, next = faces[f].normal;
        }
        if (worst > 0) ++status.empty_clusters_reseeded;
      }
      moved = std::max(moved, 1.0 - glm::dot(next, centres[c]));
      centres[c] = next;
    }
    if (moved <= options.tolerance) {
      status.converged = true;
      ++status.iterations;
      break;
    }
  }
  if (out_status) *out_status = status;
  return centres;
}

}  // namespace kcbp
