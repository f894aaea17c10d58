// Fixed-direction k-DOPs (Klosowski et al., IEEE TVCG 1998), built with the same support search
// and half-space intersection as the k-CBP, as the baseline to beat.
#pragma once
#include <array>
#include <vector>

#include <glm/vec3.hpp>

namespace kcbp {

// Directions before normalisation, one of each +/- pair; slab j of a k-DOP is the pair
// (kKdopAxes[j], -kKdopAxes[j]). A k-DOP uses the first k / 2 entries:
//   k = 6: entries 0-2 (faces of the cube), k = 14: 0-6 (+ the 4 corner diagonals),
//   k = 26: 0-12 (+ the 6 edge diagonals). k = 18 is the face and edge set: entries 0-2 and 7-12.
constexpr std::array<std::array<int, 3>, 13> kKdopAxes = {{
    {1, 0, 0}, {0, 1, 0}, {0, 0, 1},                              // 0-2   faces
    {1, 1, 1}, {1, 1, -1}, {1, -1, 1}, {-1, 1, 1},                // 3-6   corners
    {1, 1, 0}, {1, -1, 0}, {1, 0, 1}, {1, 0, -1}, {0, 1, 1}, {0, 1, -1},  // 7-12  edges
}};

// The unit outward normals of a k-DOP, k in {6, 14, 18, 26}, ordered +axis then -axis per slab.
// Throws InputError for any other k.
std::vector<glm::dvec3> kdop_normals(int k);

}  // namespace kcbp
