#include "kcbp/sphere_partition.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "kcbp/error.h"
#include "kcbp/kdop.h"

namespace kcbp {

TEST(SpherePartition, GivesExactlyKUnitNormalsForEveryK) {
  for (int k = 1; k <= 1024; ++k) {
    const auto n = equal_area_normals(k);
    ASSERT_EQ(static_cast<int>(n.size()), k);
    for (const auto& v : n) ASSERT_NEAR(glm::length(v), 1.0, 1e-15);
  }
}

TEST(SpherePartition, NormalsAreSpreadOverTheSphere) {
  // Spread: no direction is far from every normal (covering radius near that of k equal caps),
  // and the normals sum to nearly zero.
  for (int k : {6, 14, 26, 44, 100, 206}) {
    const auto n = equal_area_normals(k);
    const double cap = std::acos(1.0 - 2.0 / k);  // angular radius of a cap of area 4 pi / k
    const auto probes = equal_area_normals(2000);
    double worst = 0.0;
    for (const auto& p : probes) {
      double best = -1.0;
      for (const auto& v : n) best = std::max(best, glm::dot(p, v));
      worst = std::max(worst, std::acos(std::min(1.0, best)));
    }
    EXPECT_LT(worst, 2.0 * cap) << "k=" << k;
    glm::dvec3 sum(0.0);
    for (const auto& v : n) sum += v;
    EXPECT_LT(glm::length(sum), 0.5 * std::sqrt(static_cast<double>(k))) << "k=" << k;
  }
}

TEST(SpherePartition, IsDeterministicAndDistinct) {
  const auto a = equal_area_normals(26), b = equal_area_normals(26);
  ASSERT_EQ(a, b);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = i + 1; j < a.size(); ++j) EXPECT_LT(glm::dot(a[i], a[j]), 1.0 - 1e-6);
}

TEST(SpherePartition, RejectsNonPositiveK) { EXPECT_THROW(equal_area_normals(0), InputError); }

TEST(Kdop, TableGivesTheNamedDirectionSets) {
  EXPECT_EQ(kdop_normals(6).size(), 6u);
  EXPECT_EQ(kdop_normals(14).size(), 14u);
  EXPECT_EQ(kdop_normals(18).size(), 18u);
  EXPECT_EQ(kdop_normals(26).size(), 26u);
  // 18-DOP = faces and edges: no normal has three non-zero components.
  for (const auto& n : kdop_normals(18)) EXPECT_TRUE(n.x == 0 || n.y == 0 || n.z == 0);
  // 14-DOP = faces and corners: every normal has one or three non-zero components.
  for (const auto& n : kdop_normals(14)) {
    const int nz = (n.x != 0) + (n.y != 0) + (n.z != 0);
    EXPECT_TRUE(nz == 1 || nz == 3);
  }
  for (const auto& n : kdop_normals(26)) EXPECT_NEAR(glm::length(n), 1.0, 1e-15);
  EXPECT_THROW(kdop_normals(10), InputError);
}

}  // namespace kcbp
