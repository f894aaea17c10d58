#include "kcbp/kdop.h"

#include <glm/geometric.hpp>

#include "kcbp/error.h"

namespace kcbp {

std::vector<glm::dvec3> kdop_normals(int k) {
  std::vector<int> slabs;
  switch (k) {
    case 6: slabs = {0, 1, 2}; break;
    case 14: slabs = {0, 1, 2, 3, 4, 5, 6}; break;
    case 18: slabs = {0, 1, 2, 7, 8, 9, 10, 11, 12}; break;
    case 26: slabs = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}; break;
    default: throw InputError("k-DOP: k must be 6, 14, 18 or 26, got " + std::to_string(k));
  }
  std::vector<glm::dvec3> normals;
  for (int s : slabs) {
    const auto& a = kKdopAxes[s];
    const glm::dvec3 n = glm::normalize(glm::dvec3(a[0], a[1], a[2]));
    normals.push_back(n);
    normals.push_back(-n);
  }
  return normals;
}

}  // namespace kcbp
