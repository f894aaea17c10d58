#include "kcbp/sphere_partition.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "kcbp/error.h"

namespace kcbp {

std::vector<glm::dvec3> equal_area_normals(int k) {
  if (k < 1) throw InputError("equal_area_normals: k must be at least 1, got " + std::to_string(k));
  const double pi = M_PI;
  const double area = 4.0 * pi / k;
  const int bands = std::max(1, static_cast<int>(std::lround(pi / std::sqrt(area))));
  const double d_v = pi / bands;
  const double d_phi = area / d_v;  // d_v > 0: bands >= 1

  // Ideal (fractional) points per band, scaled so they sum to exactly k.
  std::vector<double> ideal(bands);
  for (int m = 0; m < bands; ++m) ideal[m] = 2.0 * pi * std::sin(pi * (m + 0.5) / bands) / d_phi;
  const double sum = std::accumulate(ideal.begin(), ideal.end(), 0.0);  // > 0: every band has sin > 0
  std::vector<int> count(bands);
  int assigned = 0;
  for (int m = 0; m < bands; ++m) {
    ideal[m] *= k / sum;
    count[m] = static_cast<int>(std::floor(ideal[m]));
    assigned += count[m];
  }
  // Largest remainder first; ties go to the lower band so the result is deterministic.
  std::vector<int> order(bands);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return ideal[a] - count[a] > ideal[b] - count[b]; });
  for (int i = 0; assigned < k; i = (i + 1) % bands, ++assigned) ++count[order[i]];

  std::vector<glm::dvec3> normals;
  normals.reserve(k);
  for (int m = 0; m < bands; ++m) {
    const double v = pi * (m + 0.5) / bands;
    for (int n = 0; n < count[m]; ++n) {
      // Odd bands are turned by half a step so neighbouring bands do not line up.
      const double phi = 2.0 * pi * (n + 0.5 * (m % 2)) / count[m];
      normals.emplace_back(std::sin(v) * std::cos(phi), std::sin(v) * std::sin(phi), std::cos(v));
    }
  }
  return normals;
}

}  // namespace kcbp
