// Point sets and normal sets for the support-search tests, with fixed seeds: random clouds,
// integer grids full of exact ties, clouds far from the origin, near-ties below float's
// resolution, and groups whose sizes are not multiples of the GPU work sizes.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "kcbp/support_search.h"

namespace kcbp::test {

struct OwnedProblem {
  std::vector<glm::dvec3> points;
  std::vector<glm::dvec3> normals;
  std::vector<uint32_t> members;      // empty: one implicit group of all points
  std::vector<uint32_t> group_begin;  // (G + 1) when members is used

  SupportProblem view() const {
    SupportProblem p;
    p.points = points.data();
    p.num_points = points.size();
    p.normals = normals.data();
    p.num_normals = normals.size();
    if (!group_begin.empty()) {
      static const uint32_t kNoMembers = 0;  // an empty vector's data() may be null: "no groups"
      p.members = members.empty() ? &kNoMembers : members.data();
      p.group_begin = group_begin.data();
      p.num_groups = group_begin.size() - 1;
    }
    return p;
  }
};

inline std::vector<glm::dvec3> random_normals(size_t k, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss;
  std::vector<glm::dvec3> out(k);
  for (auto& n : out) n = glm::normalize(glm::dvec3(gauss(rng), gauss(rng), gauss(rng)));
  return out;
}

// The 26 directions of the 3x3x3 lattice, unnormalised: on an integer grid every one ties exactly.
inline std::vector<glm::dvec3> lattice_normals() {
  std::vector<glm::dvec3> out;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x || y || z) out.emplace_back(x, y, z);
  return out;
}

inline OwnedProblem gaussian_cloud(size_t n, size_t k, uint32_t seed, glm::dvec3 centre = glm::dvec3(0.0), double spread = 1.0) {
  OwnedProblem p;
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss;
  p.points.resize(n);
  for (auto& q : p.points) q = centre + spread * glm::dvec3(gauss(rng), gauss(rng), gauss(rng));
  p.normals = random_normals(k, seed + 1);
  return p;
}

// (2 half + 1)^3 integer points, in scrambled order so that the lowest index is not the first drawn.
inline OwnedProblem integer_grid(int half, uint32_t seed) {
  OwnedProblem p;
  for (int x = -half; x <= half; ++x)
    for (int y = -half; y <= half; ++y)
      for (int z = -half; z <= half; ++z) p.points.emplace_back(x, y, z);
  std::shuffle(p.points.begin(), p.points.end(), std::mt19937(seed));
  p.normals = lattice_normals();
  return p;
}

// Splits the points into groups of the given sizes, each drawing its members at random (so
// groups overlap and members are unsorted); size 0 makes an empty group.
inline void make_groups(OwnedProblem& p, const std::vector<size_t>& sizes, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<uint32_t> pick(0, static_cast<uint32_t>(p.points.size() - 1));
  p.members.clear();
  p.group_begin = {0};
  for (size_t s : sizes) {
    for (size_t i = 0; i < s; ++i) p.members.push_back(pick(rng));
    p.group_begin.push_back(static_cast<uint32_t>(p.members.size()));
  }
}

// Two doubles equal bit for bit (so -inf == -inf and -0 != +0).
inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace kcbp::test
