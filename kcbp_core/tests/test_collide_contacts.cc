// Contacts: depths and normals against analytic answers, cavities, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <random>

#include "kcbp/bvh.h"
#include "kcbp/collide.h"
#include "kcbp/error.h"
#include "kcbp/hull.h"
#include "shapes.h"

namespace kcbp {
namespace {

constexpr double kDeg = M_PI / 180;

// Sphere radius minus the distance of the farthest-in face point, over all faces of the mesh.
double chordal_error(const TriMesh& m, double r) {
  double e = 0;
  for (const auto& t : m.triangles) {
    const glm::dvec3 c = (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3.0;
    e = std::max(e, r - glm::length(c));
  }
  return e;
}

Pose at(glm::dvec3 t) {
  Pose p;
  p.translation = t;
  return p;
}

const Contact& deepest(const CollideResult& r) { return r.contacts.front(); }

// Whether two answers hold the same contacts (every position of one within 1e-3 of one of the other's).
bool same_contact_set(const CollideResult& x, const CollideResult& y) {
  if (x.contacts.size() != y.contacts.size()) return false;
  for (const Contact& c : x.contacts) {
    bool matched = false;
    for (const Contact& e : y.contacts) matched = matched || glm::length(c.pos - e.pos) < 1e-3;
    if (!matched) return false;
  }
  return true;
}

TEST(Contacts, TessellatedSpheresGiveDepthAndNormalOfTheCentreLine) {
  const TriMesh ma = test::icosphere(4, 1.0), mb = test::icosphere(4, 0.7);
  const double tol = 2 * (chordal_error(ma, 1.0) + chordal_error(mb, 0.7));
  const auto a = build_mesh_bvh(ma, {}), b = build_mesh_bvh(mb, {});
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  for (int i = 0; i < 20; ++i) {
    const glm::dvec3 dir = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
    const double depth = 0.05 + 0.2 * i / 20.0;
    CollideResult r;
    ASSERT_GT(collide(*a, Pose{}, *b, at(dir * (1.7 - depth)), CollideOptions{}, r), 0);
    EXPECT_TRUE(r.intersect);
    EXPECT_NEAR(deepest(r).dist, -depth, tol) << "pose " << i;
    EXPECT_GT(glm::dot(deepest(r).normal, dir), std::cos(1 * kDeg)) << "pose " << i;
  }
}

TEST(Contacts, TessellatedSphereAgainstPrimitivesGivesAnalyticDepth) {
  const TriMesh ma = test::icosphere(4, 1.0);
  const double tol = 2 * chordal_error(ma, 1.0);
  const auto a = build_mesh_bvh(ma, {});
  const glm::dvec3 dir = glm::normalize(glm::dvec3(0.3, -0.5, 0.8));
  // Each primitive placed so that its extent along `dir` (towards the sphere) is known: d_face.
  struct P { Primitive p; double extent; };
  std::vector<P> ps;
  ps.push_back({{PrimitiveType::kSphere, {0.5, 0, 0}}, 0.5});
  ps.push_back({{PrimitiveType::kEllipsoid, {0.5, 0.5, 0.5}}, 0.5});
  for (const P& p : ps) {
    CollideResult r;
    const double depth = 0.1;
    ASSERT_GT(collide(*a, Pose{}, p.p, at(dir * (1 + p.extent - depth)), CollideOptions{}, r), 0);
    EXPECT_NEAR(deepest(r).dist, -depth, tol + 1e-3);
    EXPECT_GT(glm::dot(deepest(r).normal, dir), std::cos(1 * kDeg));
  }
}

TEST(Contacts, BoxOnTessellatedBoxGivesFourCornerContacts) {
  const auto a = build_mesh_bvh(test::box({1, 1, 0.5}, 4), {});
  Primitive box{PrimitiveType::kBox, {0.3, 0.2, 0.1}};
  CollideResult r;
  ASSERT_EQ(collide(*a, Pose{}, box, at({0.1, 0.2, 0.5 + 0.1 - 0.01}), CollideOptions{}, r), 4);
  for (const Contact& c : r.contacts) {
    EXPECT_NEAR(c.dist, -0.01, 1e-9);
    EXPECT_GT(c.normal.z, std::cos(1 * kDeg));
  }
  // The four contacts span the box's bottom face.
  double xmin = 1e9, xmax = -1e9;
  for (const Contact& c : r.contacts) xmin = std::min(xmin, c.pos.x), xmax = std::max(xmax, c.pos.x);
  EXPECT_NEAR(xmax - xmin, 0.6, 1e-6);
}

TEST(Contacts, MeshBoxOnMeshBoxGivesSpreadContactsAtTheRightDepth) {
  const auto a = build_mesh_bvh(test::box({1, 1, 0.5}, 4), {}), b = build_mesh_bvh(test::box({0.3, 0.2, 0.1}, 2), {});
  CollideResult r;
  ASSERT_EQ(collide(*a, Pose{}, *b, at({0.05, 0.02, 0.5 + 0.1 - 0.01}), CollideOptions{}, r), 4);
  for (const Contact& c : r.contacts) {
    EXPECT_NEAR(c.dist, -0.01, 1e-9);
    EXPECT_GT(c.normal.z, std::cos(1 * kDeg));
  }
}

// A rotation by `angle` about the x (axis 0) or y (axis 1) axis, at t.
Pose turned(glm::dvec3 t, int axis, double angle) {
  Pose p = at(t);
  const double c = std::cos(angle), s = std::sin(angle);
  const int i = axis == 0 ? 1 : 2, j = axis == 0 ? 2 : 0;  // the plane turned: i to j
  p.rotation[i][i] = c, p.rotation[j][j] = c, p.rotation[i][j] = s, p.rotation[j][i] = -s;  // glm: [column][row]
  return p;
}

// Two unit cubes crossed at an edge each, A turned 30 degrees about y and B 60 degrees about x,
// so that the top edge of A (along y) and the bottom edge of B (along x) are the highest and
// lowest, with faces of unequal slopes beside them; pushed 0.01 into each other along z. No
// vertex is inside the other cube and the least overlap is along the edges' cross product, z: the
// separating-axis test on the convex patch (convex_patch.cc) must find it, where the lens's
// thinnest direction leans towards the shallower faces.
TEST(Contacts, CubesCrossedAtAnEdgeEachGiveTheEdgeEdgeAxisAndDepth) {
  const auto cube = build_mesh_bvh(test::box({0.5, 0.5, 0.5}, 1), {});
  const Pose pa = turned({0, 0, 0}, 1, M_PI / 6);
  Pose pb = turned({0.1, 0.2, 0}, 0, M_PI / 3);
  double top = -INFINITY, bottom = INFINITY;  // A's highest point, B's lowest (B at height 0)
  for (const auto& v : cube->vertices) top = std::max(top, (pa.rotation * v).z), bottom = std::min(bottom, (pb.rotation * v).z);
  const double d = 0.01;
  pb.translation.z = top - bottom - d;
  CollideResult r;
  ASSERT_GE(collide(*cube, pa, *cube, pb, CollideOptions{}, r), 1);
  EXPECT_NEAR(deepest(r).dist, -d, 1e-9);
  EXPECT_GT(deepest(r).normal.z, std::cos(1e-6));
  for (const Contact& c : r.contacts) {
    EXPECT_GE(c.dist, -d - 1e-9) << "no contact deeper than the overlap";
    EXPECT_LT(std::abs(c.pos.z - (top - d / 2)), d) << "at the crossing";
    EXPECT_TRUE(c.tri_a >= 0 && c.tri_a < 12 && c.tri_b >= 0 && c.tri_b < 12) << "names a triangle of each";
  }
}

// The exact penetration of two convex meshes as posed: the least overlap over every face normal
// of both and every cross product of an edge of each whose Gauss-map arcs cross (the separating
// axis test, Gregorius), and its axis from A to B.
struct Penetration {
  double depth = INFINITY;
  glm::dvec3 normal{0.0};
};
Penetration exact_penetration(const TriMesh& ma, const Pose& pa, const TriMesh& mb, const Pose& pb) {
  struct Side {
    std::vector<glm::dvec3> v, face_normals;
    struct Edge { glm::dvec3 d, n1, n2; };
    std::vector<Edge> edges;  // between two faces of different planes
  };
  auto side = [](const TriMesh& m, const Pose& p) {
    Side s;
    for (const auto& x : m.vertices) s.v.push_back(p.rotation * x + p.translation);
    std::map<std::pair<uint32_t, uint32_t>, size_t> face_of;  // directed edge -> its face
    for (size_t t = 0; t < m.triangles.size(); ++t) {
      const auto& tri = m.triangles[t];
      s.face_normals.push_back(glm::normalize(glm::cross(s.v[tri[1]] - s.v[tri[0]], s.v[tri[2]] - s.v[tri[0]])));
      for (int k = 0; k < 3; ++k) face_of[{tri[k], tri[(k + 1) % 3]}] = t;
    }
    for (const auto& [e, t] : face_of)
      if (e.first < e.second)
        if (auto other = face_of.find({e.second, e.first}); other != face_of.end()) {
          const glm::dvec3 n1 = s.face_normals[t], n2 = s.face_normals[other->second];
          if (glm::dot(n1, n2) < 1 - 1e-12) s.edges.push_back({s.v[e.second] - s.v[e.first], n1, n2});
        }
    return s;
  };
  const Side a = side(ma, pa), b = side(mb, pb);
  Penetration best;
  auto consider = [&](glm::dvec3 u) {
    u = glm::normalize(u);
    double a_hi = -INFINITY, b_lo = INFINITY;
    for (const auto& x : a.v) a_hi = std::max(a_hi, glm::dot(u, x));
    for (const auto& x : b.v) b_lo = std::min(b_lo, glm::dot(u, x));
    if (a_hi - b_lo < best.depth) best = {a_hi - b_lo, u};  // B out along u
  };
  for (const auto& n : a.face_normals) consider(n);
  for (const auto& n : b.face_normals) consider(-n);
  auto crosses = [](glm::dvec3 p, glm::dvec3 q, glm::dvec3 r, glm::dvec3 s) {  // arcs p-q and r-s
    const glm::dvec3 qp = glm::cross(q, p), sr = glm::cross(s, r);
    const double rqp = glm::dot(r, qp), sqp = glm::dot(s, qp), psr = glm::dot(p, sr), qsr = glm::dot(q, sr);
    return rqp * sqp < 0 && psr * qsr < 0 && rqp * qsr > 0;
  };
  for (const auto& x : a.edges)
    for (const auto& y : b.edges)
      if (crosses(x.n1, x.n2, -y.n1, -y.n2)) {
        glm::dvec3 u = glm::cross(x.d, y.d);
        if (!(glm::length(u) > 1e-12 * glm::length(x.d) * glm::length(y.d))) continue;
        if (glm::dot(u, x.n1 + x.n2) < 0) u = -u;  // outward from A at its edge
        consider(u);
      }
  return best;
}

// The convex hull of points as a mesh.
TriMesh hull_mesh(const std::vector<glm::dvec3>& points) {
  const ConvexHull h = exact_hull(points);
  TriMesh m;
  m.vertices = h.points;
  m.triangles = h.triangles;
  return m;
}

// A 24-sided prism against a 400-point sphere (python's convex suite, cylinder24-sphere400): most
// of their least overlaps are along the cross product of a prism edge and a sphere edge, and
// often of a sphere edge inside the prism, under the lens, which no cut face holds. The patch's
// separating axis test takes the faces around the inside vertices for those (convex_patch.cc);
// and an edge-edge axis replaces the lens's normal where it overlaps 0.5% less (mesh_contacts.cc).
// Measured on these 40 poses: 38; 33 with the 2% margin of face axes; 26 with the cut faces alone.
TEST(Contacts, PrismAgainstFacetedSphereGetsTheExactPenetration) {
  std::vector<glm::dvec3> ring, lattice;
  for (int i = 0; i < 24; ++i)
    for (double z : {-0.04, 0.04}) ring.push_back({0.02 * std::cos(2 * M_PI * i / 24), 0.02 * std::sin(2 * M_PI * i / 24), z});
  for (int i = 0; i < 400; ++i) {  // a Fibonacci lattice: nearly uniform faces
    const double z = 1 - 2 * (i + 0.5) / 400, phi = M_PI * (1 + std::sqrt(5.0)) * (i + 0.5), rho = std::sqrt(1 - z * z);
    lattice.push_back(0.03 * glm::dvec3(rho * std::cos(phi), rho * std::sin(phi), z));
  }
  const TriMesh prism_mesh = hull_mesh(ring), ball_mesh = hull_mesh(lattice);
  const auto prism = build_mesh_bvh(prism_mesh, {}), ball = build_mesh_bvh(ball_mesh, {});
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  auto rotation = [&] {
    const glm::dvec4 q = glm::normalize(glm::dvec4(g(rng), g(rng), g(rng), g(rng)));
    const double w = q.x, x = q.y, y = q.z, z = q.w;
    return glm::dmat3(glm::dvec3(1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)),
                      glm::dvec3(2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)),
                      glm::dvec3(2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)));
  };
  int exact = 0, poses = 0;
  while (poses < 40) {
    Pose pa, pb;
    pa.rotation = rotation(), pb.rotation = rotation();
    // B along a random direction from A, as far out as leaves an exact penetration of 0.5-3 mm
    // (by bisection on it).
    const glm::dvec3 dir = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
    const double target = std::uniform_real_distribution<double>(0.5e-3, 3e-3)(rng);
    double lo = 0, hi = 0.1;
    for (int k = 0; k < 30; ++k) {
      pb.translation = dir * (0.5 * (lo + hi));
      (exact_penetration(prism_mesh, pa, ball_mesh, pb).depth > target ? lo : hi) = 0.5 * (lo + hi);
    }
    pb.translation = dir * lo;
    const Penetration truth = exact_penetration(prism_mesh, pa, ball_mesh, pb);
    if (!(truth.depth > 0)) continue;
    CollideResult r;
    ASSERT_GE(collide(*prism, pa, *ball, pb, CollideOptions{}, r), 1) << "pose " << poses;
    ++poses;
    exact += std::abs(-deepest(r).dist - truth.depth) <= 4e-6 && glm::dot(deepest(r).normal, truth.normal) > std::cos(2 * kDeg);
  }
  EXPECT_GE(exact, 35) << "of " << poses << " poses";
}

TEST(Contacts, CapsuleAndCylinderLyingOnABox) {
  const auto a = build_mesh_bvh(test::box({1, 1, 0.5}, 2), {});
  Pose lying = at({0, 0, 0.5 + 0.1 - 0.02});
  lying.rotation = glm::dmat3({1, 0, 0}, {0, 0, 1}, {0, -1, 0});  // z axis along -y... axis now horizontal
  CollideOptions o;
  o.max_contacts = 2;
  for (PrimitiveType t : {PrimitiveType::kCapsule, PrimitiveType::kCylinder}) {
    CollideResult r;
    ASSERT_EQ(collide(*a, Pose{}, Primitive{t, {0.1, 0.3, 0}}, lying, o, r), 2);
    for (const Contact& c : r.contacts) {
      EXPECT_NEAR(c.dist, -0.02, 1e-6);
      EXPECT_GT(c.normal.z, std::cos(1 * kDeg));
    }
    EXPECT_NEAR(std::abs(r.contacts[0].pos.y - r.contacts[1].pos.y), 0.6, 1e-6);  // both ends of the axis
  }
}

TEST(Contacts, MarginGivesPositiveDistances) {
  const auto a = build_mesh_bvh(test::icosphere(3, 1.0), {}), b = build_mesh_bvh(test::icosphere(3, 0.5), {});
  CollideOptions o;
  o.margin = 0.1;
  CollideResult r;
  ASSERT_GT(collide(*a, Pose{}, *b, at({0, 0, 1.55}), o, r), 0);
  EXPECT_FALSE(r.intersect);
  EXPECT_GT(deepest(r).dist, 0.0);
  EXPECT_LE(deepest(r).dist, 0.1);
  EXPECT_NEAR(deepest(r).dist, 0.05, 0.02);
  EXPECT_GT(deepest(r).normal.z, std::cos(5 * kDeg));
  o.margin = 0.01;
  EXPECT_EQ(collide(*a, Pose{}, *b, at({0, 0, 1.55}), o, r), 0);
}

TEST(Contacts, DepthChangesContinuouslyWithPose) {
  const auto a = build_mesh_bvh(test::icosphere(4, 1.0), {}), b = build_mesh_bvh(test::box({0.3, 0.3, 0.3}, 3), {});
  double prev = NAN;
  for (int i = 0; i <= 100; ++i) {
    CollideResult r;
    collide(*a, Pose{}, *b, at({0.001 * i, 0, 1.25}), CollideOptions{}, r);
    ASSERT_FALSE(r.contacts.empty());
    if (!std::isnan(prev)) {
      EXPECT_NEAR(deepest(r).dist, prev, 0.01) << "step " << i;
    }
    prev = deepest(r).dist;
  }
}

// Where the cap is one contact (MuJoCo's for a sphere or an ellipsoid against a mesh), that one
// is the smallest translation along a single direction that clears the whole set: a ball sunk
// into a torus hole is pushed up the axis by the axial distance, not sideways by its deepest point.
TEST(Contacts, OneContactCapClearsARingAlongItsAxis) {
  const auto torus = build_mesh_bvh(test::torus(1.0, 0.4, 96, 48), {});
  const auto ball = build_mesh_bvh(test::icosphere(4, 0.7), {});
  const Primitive sphere{PrimitiveType::kSphere, {0.7, 0, 0}};
  CollideOptions one;
  one.max_contacts = 1;
  // Centre on the axis at height h: the surfaces overlap by 1.1 - sqrt(1 + h^2) along the tube's
  // radius, which is at angle acos(h / sqrt(1 + h^2)) to the axis; the axial translation that
  // clears that overlap, linearised, is the overlap over the cosine (0.062 here, against 0.023).
  const double h = 0.4, overlap = 1.1 - std::sqrt(1 + h * h), axial = overlap * std::sqrt(1 + h * h) / h;
  for (bool mesh : {false, true}) {
    SCOPED_TRACE(mesh ? "ball mesh" : "sphere primitive");
    CollideResult r;
    auto query = [&](glm::dvec3 where) {
      return mesh ? collide(*torus, Pose{}, *ball, at(where), one, r) : collide(*torus, Pose{}, sphere, at(where), one, r);
    };
    ASSERT_EQ(query({0, 0, h}), 1);
    const Contact& c = r.contacts[0];
    EXPECT_GT(c.normal.z, std::cos(1 * kDeg));  // from the torus to the ball: up the axis
    EXPECT_NEAR(-c.dist, axial, 0.005);         // the meshes' chordal errors, over the cosine
    // At the ring's centre of pressure, not on the ring (radius 0.63): the primitive's contact on
    // the axis; the mesh pair's from the rays its one ring-shaped patch casts, not spread evenly.
    EXPECT_LT(std::hypot(c.pos.x, c.pos.y), mesh ? 0.25 : 0.01);
    if (mesh) continue;  // its patch has one normal, the lens's thinnest direction (known limit)
    // Off the axis towards +x the +x side is deeper: the contact pushes back towards the axis.
    ASSERT_EQ(query({0.02, 0, h}), 1);
    EXPECT_LT(r.contacts[0].normal.x, -0.01);
    EXPECT_GT(r.contacts[0].normal.z, 0.9);
  }
}

// On a convex contact the deepest candidate's own translation clears the rest: the one contact
// has that candidate's depth and normal, as with a larger cap, and for a primitive its point too
// (a mesh pair's patch acts at its centre of pressure instead).
TEST(Contacts, OneContactCapOnAConvexContactIsTheDeepest) {
  const auto box = build_mesh_bvh(test::box({1, 1, 1}, 4), {});
  const auto ball = build_mesh_bvh(test::icosphere(3, 0.5), {});
  const Primitive sphere{PrimitiveType::kSphere, {0.5, 0, 0}};
  CollideOptions one, four;
  one.max_contacts = 1;
  for (const glm::dvec3& where : {glm::dvec3(0.1, 0.2, 1.45), glm::dvec3(0.9, 0.9, 1.4), glm::dvec3(1.3, 0.3, 1.3)}) {
    for (bool mesh : {false, true}) {
      CollideResult r1, r4;
      if (mesh) {
        collide(*box, Pose{}, *ball, at(where), one, r1), collide(*box, Pose{}, *ball, at(where), four, r4);
      } else {
        collide(*box, Pose{}, sphere, at(where), one, r1), collide(*box, Pose{}, sphere, at(where), four, r4);
      }
      ASSERT_EQ(r1.contacts.size(), 1u);
      ASSERT_FALSE(r4.contacts.empty());
      EXPECT_EQ(r1.contacts[0].dist, r4.contacts[0].dist) << (mesh ? "mesh " : "sphere ") << where.x;
      EXPECT_EQ(r1.contacts[0].normal, r4.contacts[0].normal);
      if (!mesh) EXPECT_EQ(r1.contacts[0].pos, r4.contacts[0].pos);
      else EXPECT_LT(glm::length(r1.contacts[0].pos - r4.contacts[0].pos), std::sqrt(2 * 0.5 * -r4.contacts[0].dist));  // in the cap
    }
  }
}

// A contact measured from a vertex inside the other mesh names that vertex (Contact::vert_a,
// vert_b: the contact memory keeps it inside at the next query where it still is), and it is
// the vertex the depth belongs to; a primitive's contacts name none.
TEST(Contacts, PenetrationContactsNameTheVertexTheyMeasure) {
  const TriMesh small = test::box({0.3, 0.2, 0.1}, 2);
  const auto a = build_mesh_bvh(test::box({1, 1, 0.5}, 4), {}), b = build_mesh_bvh(small, {});
  const Pose pose = at({0.05, 0.02, 0.5 + 0.1 - 0.01});
  CollideResult r;
  ASSERT_EQ(collide(*a, Pose{}, *b, pose, CollideOptions{}, r), 4);
  for (const Contact& c : r.contacts) {
    EXPECT_EQ(c.vert_a, -1);  // A's vertices are all outside B
    ASSERT_GE(c.vert_b, 0);
    ASSERT_LT(static_cast<size_t>(c.vert_b), b->vertices.size());
    const glm::dvec3 v = pose.rotation * b->vertices[c.vert_b] + pose.translation;
    EXPECT_NEAR(v.z, 0.5 - 0.01, 1e-9) << "a bottom vertex of B, 0.01 below A's top";
    EXPECT_NEAR(c.pos.z, v.z - 0.5 * c.dist, 1e-9) << "the contact sits midway along that vertex's depth";
  }
  Primitive box{PrimitiveType::kBox, {0.3, 0.2, 0.1}};
  ASSERT_EQ(collide(*a, Pose{}, box, pose, CollideOptions{}, r), 4);
  for (const Contact& c : r.contacts) {
    EXPECT_EQ(c.vert_a, -1);
    EXPECT_EQ(c.vert_b, -1);
  }
}

// A ContactMemory along a jittering rest (a ball seated on a torus ring, moved by micrometres and
// microradians each query, as a resting body is): without memory the 4 contacts are re-picked
// from a ring of nearly equally deep candidates and the set changes between queries; with it the
// set stays. Then the ball is pushed hard against one side: that side's deepest point must be in
// the answer (the memory gives way to depth), the same as without memory.
TEST(Contacts, MemoryKeepsARestingSetAndGivesWayToADeeperContact) {
  // As coarse as ball_torus.xml's meshes, where each side of the contact has fewer inside
  // vertices than the rays cast per side: every one of them is a candidate, so the candidates
  // themselves hold still. (Finer meshes have more; the sample of them that gets rays then moves
  // with tiny motions, and no memory can keep a candidate that is not there: a known limit.)
  const auto torus = build_mesh_bvh(test::torus(1.0, 0.4, 48, 24), {});
  const auto ball = build_mesh_bvh(test::icosphere(3, 0.7), {});
  CollideOptions four;
  // Seated 0.004 deep (the ring's overlap 1.1 - sqrt(1 + h^2)) and 0.003 off the axis, as a
  // soft contact rests: a ring of candidates of nearly equal depths. (Measured: in this regime
  // the test passes for every seed tried; at 0.004 deep and 0.001 off, the fourth contact, a
  // shallow one the spread adds, flips between two mirror-image candidates with memory too: the
  // memory holds only contacts at least half as deep as the deepest.)
  const double kRest = std::sqrt((1.1 - 0.004) * (1.1 - 0.004) - 1), kOff = 0.003;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-1.0, 1.0);
  auto jittered = [&] {
    Pose p = at({kOff + 1e-6 * jitter(rng), 1e-6 * jitter(rng), kRest + 1e-6 * jitter(rng)});
    const double a = 1e-5 * jitter(rng);  // a small turn about x
    p.rotation = glm::dmat3(glm::dvec3(1, 0, 0), glm::dvec3(0, std::cos(a), std::sin(a)), glm::dvec3(0, -std::sin(a), std::cos(a)));
    return p;
  };
  int changes_plain = 0, changes_memory = 0;
  ContactMemory memory;
  CollideResult prev_plain, prev_memory, r;
  for (int i = 0; i < 40; ++i) {
    const Pose p = jittered();
    collide(*torus, Pose{}, *ball, p, four, r);
    ASSERT_EQ(r.contacts.size(), 4u);
    if (i > 0) changes_plain += !same_contact_set(r, prev_plain);
    prev_plain = r;
    collide(*torus, Pose{}, *ball, p, four, r, nullptr, &memory);
    ASSERT_EQ(r.contacts.size(), 4u);
    ASSERT_EQ(memory.count, 4);
    for (const Contact& c : r.contacts) EXPECT_LT(c.dist, 0.0);
    if (i > 0) changes_memory += !same_contact_set(r, prev_memory);
    prev_memory = r;
  }
  EXPECT_GT(changes_plain, 5) << "the ring's set changes under jitter without memory (the case memory is for)";
  EXPECT_EQ(changes_memory, 0);
  // Lowered to 0.4 and pushed 0.03 towards +x: the +x side of the ring is now far deeper than
  // anything remembered.
  CollideResult plain, remembered;
  collide(*torus, Pose{}, *ball, at({0.03, 0, 0.4}), four, plain);
  collide(*torus, Pose{}, *ball, at({0.03, 0, 0.4}), four, remembered, nullptr, &memory);
  ASSERT_FALSE(plain.contacts.empty());
  ASSERT_FALSE(remembered.contacts.empty());
  EXPECT_EQ(remembered.contacts[0].dist, plain.contacts[0].dist);
  EXPECT_EQ(remembered.contacts[0].pos, plain.contacts[0].pos);
  // Apart: no contact, and the memory is emptied.
  collide(*torus, Pose{}, *ball, at({0, 0, 3}), four, remembered, nullptr, &memory);
  EXPECT_TRUE(remembered.contacts.empty());
  EXPECT_EQ(memory.count, 0);
}

// Persistence (CollideOptions::persist): a slowly moving pair answers from its memory, each
// contact carried to the new pose to first order (a vertex's ray depth changed by the motion
// across the face the ray exits, d.m / n.m), and queries afresh once it has moved the tolerance
// in all, or a tenth of it in one query, or the margin or cap changed; a lone contact is never
// carried.
TEST(Contacts, PersistenceCarriesASlowPairsContactsWithinTheTolerance) {
  const auto torus = build_mesh_bvh(test::torus(1.0, 0.4, 48, 24), {});
  const auto ball = build_mesh_bvh(test::icosphere(3, 0.7), {});
  CollideOptions o;
  o.persist = 3e-5;
  const double tol = o.persist * std::min(torus->length_scale, ball->length_scale);
  const glm::dvec3 rest(0.003, 0, std::sqrt((1.1 - 0.004) * (1.1 - 0.004) - 1));
  ContactMemory memory;
  CollideResult r, found, fresh;
  collide(*torus, Pose{}, *ball, at(rest), o, found, nullptr, &memory);
  ASSERT_EQ(found.contacts.size(), 4u);
  EXPECT_FALSE(found.stats.from_contact_memory);
  // Lifted by 0.05 of the tolerance: carried, each ray's chord shortened by the lift across the
  // face it exits (the ball's vertex against the torus's face, or the torus's against the ball's).
  const glm::dvec3 lift(0, 0, 0.05 * tol);
  collide(*torus, Pose{}, *ball, at(rest + lift), o, r, nullptr, &memory);
  EXPECT_TRUE(r.stats.from_contact_memory);
  ASSERT_EQ(r.contacts.size(), found.contacts.size());
  int oblique = 0;  // contacts whose exit face lies off their normal: there the rule differs from d.n
  for (size_t i = 0; i < r.contacts.size(); ++i) {
    const Contact& c = found.contacts[i];
    ASSERT_TRUE((c.vert_b >= 0) != (c.vert_a >= 0)) << "each contact measures a vertex";
    const glm::dvec3 m = c.vert_b >= 0 ? torus->triangle_normals[c.tri_a] : ball->triangle_normals[c.tri_b];
    oblique += std::abs(glm::dot(m, c.normal)) < 0.9;
    EXPECT_NEAR(r.contacts[i].dist, c.dist + glm::dot(lift, m) / glm::dot(c.normal, m), 1e-12);
    EXPECT_EQ(r.contacts[i].normal, found.contacts[i].normal);
    EXPECT_LT(glm::length(r.contacts[i].pos - found.contacts[i].pos), tol);
  }
  EXPECT_GE(oblique, 1);
  // ... and as deep as a fresh query finds it, to within the tolerance.
  collide(*torus, Pose{}, *ball, at(rest + lift), o, fresh);
  EXPECT_NEAR(r.contacts[0].dist, fresh.contacts[0].dist, tol);
  // Onwards by 0.05 of the tolerance a query: carried until the tolerance is used up, then queried.
  int carried = 0, queried = 0;
  for (int i = 2; i <= 30; ++i) {
    collide(*torus, Pose{}, *ball, at(rest + double(i) * lift), o, r, nullptr, &memory);
    if (r.stats.from_contact_memory) ++carried;
    else ++queried;
  }
  EXPECT_GE(carried, 15);
  EXPECT_GE(queried, 1);
  // A tenth of the tolerance in one query is not slow: queried.
  collide(*torus, Pose{}, *ball, at(rest + 33.0 * lift), o, r, nullptr, &memory);
  EXPECT_FALSE(r.stats.from_contact_memory);
  collide(*torus, Pose{}, *ball, at(rest + 33.5 * lift), o, r, nullptr, &memory);
  EXPECT_TRUE(r.stats.from_contact_memory);
  // Another margin, persistence off, or the pairs asked for: queried.
  CollideOptions other = o;
  other.margin = 1e-3;
  collide(*torus, Pose{}, *ball, at(rest + 33.5 * lift), other, r, nullptr, &memory);
  EXPECT_FALSE(r.stats.from_contact_memory);
  collide(*torus, Pose{}, *ball, at(rest + 33.5 * lift), o, r, nullptr, &memory);
  EXPECT_FALSE(r.stats.from_contact_memory);  // the memory is the margin-1e-3 query's now
  other = o, other.persist = 0;
  collide(*torus, Pose{}, *ball, at(rest + 33.5 * lift), other, r, nullptr, &memory);
  EXPECT_FALSE(r.stats.from_contact_memory);
  other = o, other.want_pairs = true;
  collide(*torus, Pose{}, *ball, at(rest + 33.5 * lift), other, r, nullptr, &memory);
  EXPECT_FALSE(r.stats.from_contact_memory);
  EXPECT_FALSE(r.pairs.empty());
  // A cap of one: never carried.
  other = o, other.max_contacts = 1;
  collide(*torus, Pose{}, *ball, at(rest), other, r, nullptr, &memory);
  collide(*torus, Pose{}, *ball, at(rest + lift), other, r, nullptr, &memory);
  EXPECT_EQ(memory.count, 1);
  EXPECT_FALSE(r.stats.from_contact_memory);
  // A box primitive resting in a mesh bowl: carried the same way.
  const auto bowl = build_mesh_bvh(test::bowl(1.0, 0.85, 16, 32), {});
  const Primitive box{PrimitiveType::kBox, {0.2, 0.2, 0.05}};
  const glm::dvec3 seated(0, 0, -0.85 + 0.05 + 0.03 - 0.002);
  collide(*bowl, Pose{}, box, at(seated), o, found, nullptr, &memory);
  ASSERT_GE(found.contacts.size(), 2u);
  EXPECT_FALSE(found.stats.from_contact_memory);
  const double box_tol = o.persist * std::min(bowl->length_scale, 2 * glm::length(box.size));
  collide(*bowl, Pose{}, box, at(seated + glm::dvec3(0.05 * box_tol, 0, 0)), o, r, nullptr, &memory);
  EXPECT_TRUE(r.stats.from_contact_memory);
  EXPECT_EQ(r.contacts.size(), found.contacts.size());
}

// Tracking (CollideOptions::track): while the intersecting pairs stay those of the generating
// query and the pair has moved less than track x size since, the remembered vertices are measured
// again: the vertices a generation from the same memory keeps, at its depths to within the turn
// of its normal; anything else generates afresh.
TEST(Contacts, TrackingMeasuresTheRememberedVerticesAgainWhileThePairsStay) {
  const auto torus = build_mesh_bvh(test::torus(1.0, 0.4, 48, 24), {});
  const auto ball = build_mesh_bvh(test::icosphere(3, 0.7), {});
  CollideOptions o;
  o.track = 2e-4;
  const double size = std::min(torus->length_scale, ball->length_scale);
  const glm::dvec3 rest(0.003, 0, std::sqrt((1.1 - 0.004) * (1.1 - 0.004) - 1));
  ContactMemory memory;
  CollideResult found, r, fresh;
  CollideOptions want_pairs = o;
  want_pairs.want_pairs = true;
  collide(*torus, Pose{}, *ball, at(rest), want_pairs, found);
  collide(*torus, Pose{}, *ball, at(rest), o, r, nullptr, &memory);
  ASSERT_EQ(r.contacts.size(), 4u);
  EXPECT_FALSE(r.stats.tracked);
  EXPECT_TRUE(memory.generated);
  // Lifted a little at a time: tracked while the pairs are the same, each contact then what a
  // generation from the same memory finds (with tracking off), and a fresh query within 2x the motion.
  int tracked = 0;
  double turn = 0, depth = 0, shift = 0;
  for (int i = 1; i <= 20; ++i) {
    const glm::dvec3 pose = rest + glm::dvec3(0, 0, 2e-7 * size * i);
    CollideResult listed;
    collide(*torus, Pose{}, *ball, at(pose), want_pairs, listed);
    ContactMemory before = memory;
    collide(*torus, Pose{}, *ball, at(pose), o, r, nullptr, &memory);
    EXPECT_EQ(r.stats.tracked, listed.pairs == found.pairs) << i;
    if (!r.stats.tracked) {
      found = listed;
      continue;
    }
    ++tracked;
    CollideOptions generate = o;
    generate.track = 0;
    collide(*torus, Pose{}, *ball, at(pose), generate, fresh, nullptr, &before);
    ASSERT_EQ(fresh.contacts.size(), r.contacts.size()) << i;
    // The same vertices; the generation's normal (here the patch's mean, which moves with the
    // pose) turns a little where the tracked one stays, so depths and points agree to that.
    for (size_t k = 0; k < r.contacts.size(); ++k) {
      EXPECT_EQ(r.contacts[k].vert_a, fresh.contacts[k].vert_a) << i;
      EXPECT_EQ(r.contacts[k].vert_b, fresh.contacts[k].vert_b) << i;
      turn = std::max(turn, glm::length(r.contacts[k].normal - fresh.contacts[k].normal));
      depth = std::max(depth, std::abs(r.contacts[k].dist - fresh.contacts[k].dist));
      shift = std::max(shift, glm::length(r.contacts[k].pos - fresh.contacts[k].pos));
    }
  }
  EXPECT_GE(tracked, 10);
  // Measured: a turn of 2.1e-4, depths and points within 3% and 4% of the 9.7e-6 lift.
  const double lifted = 2e-7 * size * 20;
  EXPECT_LT(turn, 1e-3);
  EXPECT_LT(depth, 0.1 * lifted);
  EXPECT_LT(shift, 0.1 * lifted);
  // Past the tolerance since the generation (a tolerance far below this motion): generated.
  const glm::dvec3 last = rest + glm::dvec3(0, 0, 2e-7 * size * 20);
  CollideOptions tight = o;
  tight.track = 1e-9;
  ContactMemory copy = memory;
  collide(*torus, Pose{}, *ball, at(last + glm::dvec3(0, 0, 1e-8 * size)), tight, r, nullptr, &copy);
  EXPECT_FALSE(r.stats.tracked);
  // A remembered normal turned round: its ray leaves the torus beyond the depth the motion
  // allows (the far side of the tube): generated.
  copy = memory;
  copy.normal[0] = -copy.normal[0];
  collide(*torus, Pose{}, *ball, at(last), o, r, nullptr, &copy);
  EXPECT_FALSE(r.stats.tracked);
  ASSERT_FALSE(r.contacts.empty());
  // A remembered vertex of the torus outside the ball, allowed a deep ray: its ray along the
  // contact's normal (into the ball) enters the ball first, so the vertex is not inside: generated.
  copy = memory;
  ASSERT_GE(copy.vert_a[0], 0);  // the deepest contact is a torus vertex inside the ball
  const glm::dvec3 centre = last, d = -copy.normal[0];  // the ray the tracked query casts: B to A
  int32_t outside = -1;
  for (uint32_t v = 0; v < torus->vertices.size() && outside < 0; ++v) {
    const glm::dvec3 p = torus->vertices[v];
    const glm::dvec3 w = p - centre;
    const double bq = glm::dot(w, d), cq = glm::dot(w, w) - 0.69 * 0.69;  // meets a sphere inside the ball's faces
    if (glm::length(w) > 0.75 && bq < 0 && bq * bq - cq > 0) outside = static_cast<int32_t>(torus->weld[v]);
  }
  ASSERT_GE(outside, 0);
  copy.vert_a[0] = outside, copy.dist[0] = -2.0;
  collide(*torus, Pose{}, *ball, at(last), o, r, nullptr, &copy);
  EXPECT_FALSE(r.stats.tracked);
  // Another margin, the pairs asked for, or tracking off: generated.
  copy = memory;
  CollideOptions wider = o;
  wider.margin = 1e-3;
  collide(*torus, Pose{}, *ball, at(last), wider, r, nullptr, &copy);
  EXPECT_FALSE(r.stats.tracked);
  copy = memory;
  collide(*torus, Pose{}, *ball, at(last), want_pairs, r, nullptr, &copy);
  EXPECT_FALSE(r.stats.tracked);
  copy = memory;
  CollideOptions off = o;
  off.track = 0;
  collide(*torus, Pose{}, *ball, at(last), off, r, nullptr, &copy);
  EXPECT_FALSE(r.stats.tracked);
  EXPECT_FALSE(copy.generated);
  // Moved on by a tenth of the ball's radius: other pairs, generated.
  copy = memory;
  collide(*torus, Pose{}, *ball, at(last + glm::dvec3(0.07, 0, -0.02)), o, r, nullptr, &copy);
  EXPECT_FALSE(r.stats.tracked);
  EXPECT_TRUE(copy.generated);
}

// A mesh against a plane: its vertices within the margin, midway to the plane, normal from the
// mesh into the plane; a tilted plane; apart; and the ring of equally deep vertices a torus lying
// on the plane stands on keeps one set with a memory under jitter (and changes it without).
TEST(Plane, VerticesBelowThePlaneWithTheirDepthsAndAMemoryThatKeepsTheSet) {
  const auto cube = build_mesh_bvh(test::box({0.5, 0.5, 0.5}, 2), {});
  CollideOptions o;
  o.max_contacts = 4;
  CollideResult r;
  // The cube's bottom face 0.01 below the plane z = 0.
  ASSERT_EQ(collide_plane(*cube, at({0, 0, 0.49}), Pose{}, o, r), 4);
  EXPECT_TRUE(r.intersect);
  for (const Contact& c : r.contacts) {
    EXPECT_NEAR(c.dist, -0.01, 1e-12);
    EXPECT_NEAR(c.pos.z, -0.005, 1e-12);
    EXPECT_EQ(c.normal, glm::dvec3(0, 0, -1));
  }
  double x_span = 0;  // the spread keeps the corners: contacts span the face
  for (const Contact& c : r.contacts) x_span = std::max(x_span, std::abs(c.pos.x));
  EXPECT_NEAR(x_span, 0.5, 1e-12);
  // A plane tilted 30 degrees about x, through the cube's centre: half the cube below it.
  Pose tilted;
  const double a = 30 * kDeg;
  tilted.rotation = glm::dmat3(glm::dvec3(1, 0, 0), glm::dvec3(0, std::cos(a), std::sin(a)), glm::dvec3(0, -std::sin(a), std::cos(a)));
  ASSERT_GT(collide_plane(*cube, Pose{}, tilted, o, r), 0);
  const glm::dvec3 up = tilted.rotation[2];
  EXPECT_NEAR(r.contacts[0].dist, -0.5 * (std::cos(a) + std::sin(a)), 1e-12);  // the deepest corner
  EXPECT_NEAR(glm::dot(r.contacts[0].normal, -up), 1.0, 1e-12);
  // Above by 0.1: nothing, unless the margin reaches it.
  EXPECT_EQ(collide_plane(*cube, at({0, 0, 0.6}), Pose{}, o, r), 0);
  EXPECT_FALSE(r.intersect);
  CollideOptions near = o;
  near.margin = 0.2;
  ASSERT_EQ(collide_plane(*cube, at({0, 0, 0.6}), Pose{}, near, r), 4);
  EXPECT_NEAR(r.contacts[0].dist, 0.1, 1e-12);
  EXPECT_FALSE(r.intersect);
  // A NaN pose: an error, no contacts.
  Pose bad = at({0, 0, std::nan("")});
  EXPECT_THROW(collide_plane(*cube, bad, Pose{}, o, r), InputError);

  // The torus lying on the plane stands on a ring of equally deep vertices.
  const auto torus = build_mesh_bvh(test::torus(1.0, 0.4, 48, 24), {});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-1.0, 1.0);
  ContactMemory memory;
  CollideResult prev_plain, prev_memory;
  int changes_plain = 0, changes_memory = 0;
  for (int i = 0; i < 40; ++i) {
    Pose p = at({1e-6 * jitter(rng), 1e-6 * jitter(rng), 0.4 - 0.003 + 1e-7 * jitter(rng)});
    // A tilt of 1e-6 about a random horizontal axis: the deepest of the ring goes round it.
    const double phi = M_PI * jitter(rng), b = 1e-6;
    const glm::dvec3 k(std::cos(phi), std::sin(phi), 0);
    const glm::dmat3 kx(glm::dvec3(0, k.z, -k.y), glm::dvec3(-k.z, 0, k.x), glm::dvec3(k.y, -k.x, 0));  // cross(k, .)
    p.rotation = glm::dmat3(1.0) + std::sin(b) * kx + (1 - std::cos(b)) * (kx * kx);  // Rodrigues
    collide_plane(*torus, p, Pose{}, o, r);
    ASSERT_EQ(r.contacts.size(), 4u);
    if (i > 0) changes_plain += !same_contact_set(r, prev_plain);
    prev_plain = r;
    collide_plane(*torus, p, Pose{}, o, r, &memory);
    ASSERT_EQ(r.contacts.size(), 4u);
    if (i > 0) changes_memory += !same_contact_set(r, prev_memory);
    prev_memory = r;
  }
  EXPECT_GT(changes_plain, 5) << "the ring's vertices tie: re-chosen, the set changes";
  EXPECT_EQ(changes_memory, 0);
}

// Cavities: contact only where the surfaces meet, never where only the hulls would.
TEST(Cavities, SphereInsideBowlTouchesNothingUntilItReachesTheWall) {
  const auto bowl = build_mesh_bvh(test::bowl(1.0, 0.85, 16, 32), {});
  const auto ball = build_mesh_bvh(test::icosphere(3, 0.3), {});
  CollideResult r;
  EXPECT_EQ(collide(*bowl, Pose{}, *ball, at({0, 0, -0.4}), CollideOptions{}, r), 0);
  EXPECT_FALSE(r.intersect);
  ASSERT_GT(collide(*bowl, Pose{}, *ball, at({0, 0, -0.85 + 0.3 - 0.02}), CollideOptions{}, r), 0);
  EXPECT_TRUE(r.intersect);
  EXPECT_GT(deepest(r).normal.z, std::cos(3 * kDeg));  // from the bowl up into the ball
  EXPECT_NEAR(deepest(r).dist, -0.02, 0.01);
  Primitive sphere{PrimitiveType::kSphere, {0.3, 0, 0}};
  EXPECT_EQ(collide(*bowl, Pose{}, sphere, at({0, 0, -0.4}), CollideOptions{}, r), 0);
}

TEST(Cavities, SphereInTorusHole) {
  const auto t = build_mesh_bvh(test::torus(1.0, 0.4, 48, 24), {});
  const auto ball = build_mesh_bvh(test::icosphere(3, 0.5), {});
  CollideResult r;
  EXPECT_EQ(collide(*t, Pose{}, *ball, at({0.05, 0, 0}), CollideOptions{}, r), 0);
  EXPECT_FALSE(r.intersect);
  EXPECT_EQ(collide(*t, Pose{}, Primitive{PrimitiveType::kSphere, {0.5, 0, 0}}, at({0.05, 0, 0}), CollideOptions{}, r), 0);
  EXPECT_GT(collide(*t, Pose{}, *ball, at({0.2, 0, 0}), CollideOptions{}, r), 0);  // now it reaches the tube
}

TEST(Cavities, PegInItsHole) {
  const char* dir = std::getenv("KCBP_MODELS");
  const std::string m = std::string(dir ? dir : "models") + "/meshes/";
  const auto hole = build_mesh_bvh(read_mesh(m + "factory_round_hole_8mm.obj"), {});
  const auto peg = build_mesh_bvh(read_mesh(m + "factory_round_peg_8mm.obj"), {});
  CollideResult r;
  EXPECT_EQ(collide(*hole, Pose{}, *peg, Pose{}, CollideOptions{}, r), 0);  // as shipped: inserted with clearance
  EXPECT_FALSE(r.intersect);
  EXPECT_GT(collide(*hole, Pose{}, *peg, at({0.002, 0, 0}), CollideOptions{}, r), 0);  // pushed into the wall
}

TEST(BadInput, DegenerateSoupOpenAndOneTriangleMeshesGiveFiniteContacts) {
  TriMesh soup;
  soup.name = "soup";
  // A triangle soup: every triangle has its own vertices; plus a zero-area and a repeated triangle.
  const TriMesh ico = test::icosphere(2, 1.0);
  for (size_t t = 0; t < ico.triangles.size(); t += 2) {  // every other face: open
    const uint32_t base = static_cast<uint32_t>(soup.vertices.size());
    for (uint32_t v : ico.triangles[t]) soup.vertices.push_back(ico.vertices[v]);
    soup.triangles.push_back({base, base + 1, base + 2});
    soup.triangles.push_back({base, base + 1, base + 2});  // duplicate face (non-manifold)
    soup.triangles.push_back({base, base, base + 1});      // zero area
  }
  TriMesh one;
  one.name = "one";
  one.vertices = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}};
  one.triangles = {{0, 1, 2}};
  const auto a = build_mesh_bvh(soup, {}), b = build_mesh_bvh(one, {});
  EXPECT_EQ(bvh_stats(*b).nodes, 1);
  int hits = 0;
  for (int i = 0; i < 50; ++i) {
    CollideResult r;
    CollideOptions o;
    o.margin = 0.05;
    collide(*a, Pose{}, *b, at({0, 0, -1.2 + 0.05 * i}), o, r);
    hits += r.intersect;
    for (const Contact& c : r.contacts) {
      EXPECT_TRUE(std::isfinite(c.dist) && std::isfinite(c.pos.x) && std::isfinite(c.normal.x));
      EXPECT_NEAR(glm::length(c.normal), 1.0, 1e-9);
    }
    collide(*a, Pose{}, Primitive{PrimitiveType::kBox, {0.2, 0.2, 0.2}}, at({0, 0, -1.2 + 0.05 * i}), o, r);
    for (const Contact& c : r.contacts) EXPECT_TRUE(std::isfinite(c.dist) && std::isfinite(c.normal.x));
  }
  EXPECT_GT(hits, 5);
}

TEST(BadInput, NanPoseThrowsAndLeavesNoContacts) {
  const auto a = build_mesh_bvh(test::icosphere(2, 1.0), {});
  CollideResult r;
  collide(*a, Pose{}, *a, at({0.5, 0, 0}), CollideOptions{}, r);
  ASSERT_FALSE(r.contacts.empty());
  EXPECT_THROW(collide(*a, Pose{}, *a, at({NAN, 0, 0}), CollideOptions{}, r), InputError);
  EXPECT_TRUE(r.contacts.empty());
  EXPECT_FALSE(r.intersect);
  EXPECT_THROW(collide(*a, at({0, INFINITY, 0}), Primitive{PrimitiveType::kSphere, {1, 0, 0}}, Pose{}, CollideOptions{}, r), InputError);
  EXPECT_TRUE(r.contacts.empty());
}

TEST(BadInput, UnusableMeshesAndOptionsThrow) {
  TriMesh empty;
  empty.name = "empty.obj";
  empty.vertices = {{0, 0, 0}};
  EXPECT_THROW(build_mesh_bvh(empty, {}), InputError);
  TriMesh nan = test::icosphere(1);
  nan.vertices[3].y = NAN;
  EXPECT_THROW(build_mesh_bvh(nan, {}), InputError);
  TriMesh bad_index = test::icosphere(1);
  bad_index.triangles[0][1] = 9999;
  EXPECT_THROW(build_mesh_bvh(bad_index, {}), InputError);
  MeshBvhOptions k3;
  k3.k = 3;
  EXPECT_THROW(build_mesh_bvh(test::icosphere(1), k3), InputError);
  // Beyond float range embree's builder asserted and aborted the process (found by the bad-input
  // catalogue): build_mesh_bvh itself must refuse it.
  TriMesh huge = test::icosphere(1);
  for (auto& v : huge.vertices) v *= 1e39;
  EXPECT_THROW(build_mesh_bvh(huge, {}), InputError);
  // A matrix that is not a rotation would transform normals off unit length (found by fuzzing).
  Pose sheared;
  sheared.rotation[1][0] = 0.5;
  CollideResult sheared_result;
  EXPECT_THROW(collide(*build_mesh_bvh(test::icosphere(1), {}), Pose{}, *build_mesh_bvh(test::icosphere(1), {}), sheared,
                       CollideOptions{}, sheared_result),
               InputError);
  TriMesh big = test::icosphere(1);
  for (auto& v : big.vertices) v *= 1e30;  // inside the supported range
  EXPECT_NO_THROW(build_mesh_bvh(big, {}));
  const auto a = build_mesh_bvh(test::icosphere(1), {});
  CollideOptions zero;
  zero.max_contacts = 0;
  CollideResult r;
  EXPECT_THROW(collide(*a, Pose{}, *a, Pose{}, zero, r), InputError);
  EXPECT_THROW(collide(*a, Pose{}, Primitive{PrimitiveType::kBox, {1, -1, 1}}, Pose{}, CollideOptions{}, r), InputError);
}

TEST(Pose, FromMujocoReadsRowMajorMatrices) {
  const double xpos[3] = {1, 2, 3}, xmat[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1};  // 90 degrees about z
  const Pose p = Pose::from_mujoco(xpos, xmat);
  const glm::dvec3 x = p.rotation * glm::dvec3(1, 0, 0) + p.translation;
  EXPECT_NEAR(x.x, 1, 1e-15);
  EXPECT_NEAR(x.y, 3, 1e-15);
  EXPECT_NEAR(x.z, 3, 1e-15);
}

}  // namespace
}  // namespace kcbp
