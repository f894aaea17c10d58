// Face orientation before the BVH: an inside-out mesh, or one with some faces turned, collides
// as the same mesh wound outward; shapes whose winding is already right are left alone.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "kcbp/bvh.h"
#include "kcbp/collide.h"
#include "shapes.h"

namespace kcbp {
namespace {

TriMesh turned(TriMesh m, int every = 1) {
  for (size_t t = 0; t < m.triangles.size(); t += every) std::swap(m.triangles[t][1], m.triangles[t][2]);
  return m;
}

Pose at(glm::dvec3 t) {
  Pose p;
  p.translation = t;
  return p;
}

// The contacts of a sphere mesh (radius 0.3) at the given places against `mesh`.
std::vector<CollideResult> probe(const MeshBvh& mesh, const std::vector<glm::dvec3>& places) {
  const auto ball = build_mesh_bvh(test::icosphere(2, 0.3), {});
  std::vector<CollideResult> out;
  for (const glm::dvec3& p : places) {
    CollideOptions o;
    o.max_contacts = 4;
    CollideResult r;
    collide(mesh, Pose{}, *ball, at(p), o, r);
    out.push_back(r);
  }
  return out;
}

void expect_same_contacts(const std::vector<CollideResult>& x, const std::vector<CollideResult>& y) {
  ASSERT_EQ(x.size(), y.size());
  int touching = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    ASSERT_EQ(x[i].contacts.size(), y[i].contacts.size()) << "probe " << i;
    touching += !x[i].contacts.empty();
    for (size_t c = 0; c < x[i].contacts.size(); ++c) {
      EXPECT_EQ(x[i].contacts[c].dist, y[i].contacts[c].dist) << "probe " << i;
      EXPECT_EQ(x[i].contacts[c].normal, y[i].contacts[c].normal) << "probe " << i;
      EXPECT_EQ(x[i].contacts[c].pos, y[i].contacts[c].pos) << "probe " << i;
    }
  }
  EXPECT_EQ(touching, static_cast<int>(x.size())) << "every probe should touch the mesh";
}

TEST(Orient, InsideOutBowlCollidesAsTheBowl) {
  const TriMesh bowl = test::bowl(1.0, 0.9, 24, 32);
  const auto right = build_mesh_bvh(bowl, {}), inside_out = build_mesh_bvh(turned(bowl), {});
  EXPECT_EQ(bvh_stats(*right).turned_faces, 0);
  EXPECT_FALSE(bvh_stats(*right).inside_out);
  EXPECT_TRUE(bvh_stats(*inside_out).inside_out);
  EXPECT_EQ(bvh_stats(*inside_out).turned_faces, static_cast<int>(bowl.triangles.size()));
  EXPECT_EQ(inside_out->triangles, right->triangles);
  // Bowl of radii 1 and 0.9 below z = 0: the inner bottom and wall, the outer bottom, the rim.
  const std::vector<glm::dvec3> places = {{0, 0, -0.62}, {0.44, 0, -0.44}, {0, 0.1, -1.28}, {0.95, 0, 0.28}};
  expect_same_contacts(probe(*right, places), probe(*inside_out, places));
}

TEST(Orient, SomeTurnedFacesOfATorusAreTurnedBack) {
  const TriMesh torus = test::torus(1.0, 0.35, 32, 16);
  const TriMesh some = turned(torus, 7);  // one face in seven
  const auto right = build_mesh_bvh(torus, {}), fixed = build_mesh_bvh(some, {});
  EXPECT_EQ(bvh_stats(*fixed).turned_faces, static_cast<int>((torus.triangles.size() + 6) / 7));
  EXPECT_EQ(bvh_stats(*fixed).inconsistent_pieces, 1);
  EXPECT_FALSE(bvh_stats(*fixed).inside_out);
  EXPECT_EQ(fixed->triangles, right->triangles);
  // Tube of radius 0.35 about the unit circle: its top, outer and inner sides.
  const std::vector<glm::dvec3> places = {{1, 0, 0.63}, {0, 1.63, 0}, {0.37, 0, 0}, {-0.6, -0.6, 0.3}};
  expect_same_contacts(probe(*right, places), probe(*fixed, places));
  // Most faces turned: the smaller area (the six in seven that were right) is what turns, and
  // then the torus is inside out and turns as a whole.
  const auto mostly = build_mesh_bvh(turned(turned(torus), 7), {});
  EXPECT_EQ(mostly->triangles, right->triangles);
}

// A torus with a hole in its surface (20 faces gone) is open: no volume to read the winding from.
// Turned inside out, rays from its faces along their normals cross it an odd number of times,
// and it is turned back. A lone open sheet (a disc) has no inside: either winding is kept.
TEST(Orient, OpenMeshesAreWoundOutwardByRayParity) {
  TriMesh holed = test::torus(1.0, 0.35, 32, 16);
  holed.triangles.erase(holed.triangles.begin() + 100, holed.triangles.begin() + 120);
  const auto right = build_mesh_bvh(holed, {}), fixed = build_mesh_bvh(turned(holed), {});
  EXPECT_EQ(bvh_stats(*right).turned_faces, 0);
  EXPECT_FALSE(bvh_stats(*fixed).inside_out);  // no closed piece
  EXPECT_EQ(bvh_stats(*fixed).open_pieces_turned, 1);
  EXPECT_EQ(fixed->triangles, right->triangles);
  TriMesh disc;
  disc.vertices.push_back({0, 0, 0});
  for (int i = 0; i < 16; ++i) disc.vertices.push_back({std::cos(2 * M_PI * i / 16), std::sin(2 * M_PI * i / 16), 0});
  for (uint32_t i = 0; i < 16; ++i) disc.triangles.push_back({0, 1 + i, 1 + (i + 1) % 16});
  for (const TriMesh& d : {disc, turned(disc)}) {
    const auto b = build_mesh_bvh(d, {});
    EXPECT_EQ(bvh_stats(*b).turned_faces, 0);
    EXPECT_EQ(b->triangles, d.triangles);
  }
}

TEST(Orient, HollowShellKeepsItsInnerWallInward) {
  // A ball with a spherical cavity: the outer surface outward, the inner one facing the cavity
  // (inward), as a closed solid with a void is wound. Only the sum of volumes decides.
  TriMesh outer = test::icosphere(2, 1.0), inner = turned(test::icosphere(2, 0.6));
  TriMesh hollow = outer;
  const uint32_t base = static_cast<uint32_t>(hollow.vertices.size());
  hollow.vertices.insert(hollow.vertices.end(), inner.vertices.begin(), inner.vertices.end());
  for (auto t : inner.triangles) hollow.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  const auto b = build_mesh_bvh(hollow, {});
  EXPECT_EQ(bvh_stats(*b).turned_faces, 0);
  EXPECT_EQ(b->triangles, hollow.triangles);
  const auto flipped = build_mesh_bvh(turned(hollow), {});
  EXPECT_TRUE(bvh_stats(*flipped).inside_out);
  EXPECT_EQ(flipped->triangles, hollow.triangles);
}

TEST(Orient, MoebiusStripAndBackToBackSheetAreLeftAlone) {
  // A Moebius strip: no winding agrees all round.
  TriMesh strip;
  const int n = 24;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    for (double s : {-0.2, 0.2}) {
      const double r = 1 + s * std::cos(a / 2);
      strip.vertices.push_back({r * std::cos(a), r * std::sin(a), s * std::sin(a / 2)});
    }
  }
  for (int i = 0; i < n; ++i) {
    const uint32_t a0 = 2 * i, a1 = 2 * i + 1;
    // The last band joins the first with its two edges swapped: the half twist.
    const uint32_t b0 = i + 1 < n ? 2 * (i + 1) : 1, b1 = i + 1 < n ? 2 * (i + 1) + 1 : 0;
    strip.triangles.push_back({a0, b0, a1});
    strip.triangles.push_back({a1, b0, b1});
  }
  const auto s = build_mesh_bvh(strip, {});
  EXPECT_EQ(bvh_stats(*s).non_orientable_pieces, 1);
  EXPECT_EQ(s->triangles, strip.triangles);
  // Two faces back to back enclose nothing: no winding is wrong.
  TriMesh sheet;
  sheet.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  sheet.triangles = {{0, 1, 2}, {0, 2, 1}};
  const auto back_to_back = build_mesh_bvh(sheet, {});
  EXPECT_EQ(bvh_stats(*back_to_back).turned_faces, 0);
  EXPECT_FALSE(bvh_stats(*back_to_back).inside_out);
}

}  // namespace
}  // namespace kcbp
