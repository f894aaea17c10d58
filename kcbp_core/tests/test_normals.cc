#include "kcbp/normals.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "kcbp/error.h"
#include "kcbp/hull.h"
#include "test_support.h"

namespace kcbp {
namespace {

std::vector<HullFace> box_faces(double sx, double sy, double sz) {
  std::vector<glm::dvec3> pts;
  for (int i = 0; i < 8; ++i) pts.emplace_back(i & 1 ? sx : -sx, i & 2 ? sy : -sy, i & 4 ? sz : -sz);
  return exact_hull(pts).merged_faces();
}

TEST(Normals, MergedFacesOfABoxAreItsSixFaces) {
  const auto faces = box_faces(1, 2, 3);
  ASSERT_EQ(faces.size(), 6u);
  double area = 0;
  for (const auto& f : faces) {
    area += f.area;
    EXPECT_EQ(f.vertices.size(), 4u);
  }
  EXPECT_NEAR(area, 88.0, 1e-9);  // 2 x 4 x 6 box: 2 (2*4 + 2*6 + 4*6)
}

TEST(Normals, SixMeansOfABoxAreItsFaceNormals) {
  const auto faces = box_faces(1, 2, 3);
  for (int keep : {0, 2, 6}) {
    KmeansStatus status;
    const auto n = cluster_normals(faces, 6, keep, {}, &status);
    ASSERT_EQ(n.size(), 6u);
    EXPECT_TRUE(status.converged);
    for (const auto& f : faces) {
      double best = -1;
      for (const auto& m : n) best = std::max(best, glm::dot(m, f.normal));
      EXPECT_GT(best, 1 - 1e-12) << "keep " << keep;
    }
  }
}

TEST(Normals, KeptNormalsAreTheLargestFaces) {
  const auto faces = box_faces(1, 2, 3);  // largest faces: +-x (area 24)
  const auto n = cluster_normals(faces, 8, 2, {});
  EXPECT_NEAR(std::fabs(n[0].x), 1.0, 1e-15);
  EXPECT_NEAR(std::fabs(n[1].x), 1.0, 1e-15);
}

TEST(Normals, EmptyClustersAreReseededAndTheResultIsDeterministic) {
  const auto faces = box_faces(1, 1, 1);  // 6 samples, 26 centres
  KmeansStatus status;
  const auto a = cluster_normals(faces, 26, 0, {}, &status);
  const auto b = cluster_normals(faces, 26, 0, {});
  EXPECT_EQ(a, b);
  ASSERT_EQ(a.size(), 26u);
  for (const auto& m : a) EXPECT_NEAR(glm::length(m), 1.0, 1e-12);
  EXPECT_GT(status.empty_clusters_reseeded, 0);
}

TEST(Normals, BadKOrKeepIsAnError) {
  const auto faces = box_faces(1, 1, 1);
  EXPECT_THROW(cluster_normals(faces, 3, 0, {}), InputError);
  EXPECT_THROW(cluster_normals(faces, 6, 7, {}), InputError);
}

}  // namespace
}  // namespace kcbp
