// The question MuJoCo asks a collision function, answered for triangle meshes: which contacts
// (position, unit normal from the first shape to the second, signed distance, negative when
// penetrating) exist between two shapes within a margin, reduced to at most max_contacts.
//
// Every query runs on const, shared data and is safe from many threads at once.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "kcbp/mesh_io.h"
#include "kcbp/support_search.h"

namespace kcbp {

// A rigid pose: world = rotation * local + translation.
struct Pose {
  glm::dmat3 rotation{1.0};
  glm::dvec3 translation{0.0};
  // From MuJoCo's geom_xpos (3) and row-major geom_xmat (9).
  static Pose from_mujoco(const double* xpos, const double* xmat);
};

struct Contact {
  glm::dvec3 pos{0.0};     // world frame, midway between the two surfaces
  glm::dvec3 normal{0.0};  // world frame, unit, from shape A to shape B
  double dist = 0.0;       // signed distance, negative when penetrating, at most the margin
  int32_t tri_a = -1;      // triangle of A involved, -1 for a primitive
  int32_t tri_b = -1;      // triangle of B involved, -1 for a primitive
  // Where the contact measures a vertex of one mesh inside the other (a mesh pair's
  // penetration): that vertex (welded index) of A or of B; -1 otherwise.
  int32_t vert_a = -1, vert_b = -1;
};

// Where the one normal set shared by all of a mesh's nodes comes from.
enum class NodeNormals {
  kMeshKcbp,   // the mesh's own k-CBP normals (build_kcbp); falls back to kEqualArea for a flat mesh
  kEqualArea,  // the equal-area partition of the sphere (no hull, fastest build)
};

struct MeshBvhOptions {
  int k = 26;       // planes per node volume (k-CBP), [4, 1024]
  int keep = -1;    // kept hull faces (thesis a); -1: default of BuildOptions
  int grid = 10;    // approximate-hull grid (thesis xi)
  // Triangles per leaf, [1, 64] (Embree caps leaves at 32). Measured against 4 (instructions per
  // query, kcbp collide on kcbp_bench_collide's four pairs, k 26): deep overlaps 5-10% fewer, cold
  // resting contact 4-10%, a ball sunk 11 mm into the torus ring 14%; compiles 3-5% fewer; the
  // scenes' steps from their candidate caches within 2%. 12 and 16 were no better overall.
  int leaf = 8;
  const SupportSearch* search = nullptr;  // nullptr: the fast CPU search
  // Added with the collision core (defaults keep older callers' behaviour well defined):
  NodeNormals normals = NodeNormals::kMeshKcbp;
  int refine_iterations = 0;  // volume-descent steps of build_kcbp for the mesh's normals (0: thesis method)
  // Vertices of inner nodes' k-CBPs (the AABB clipped by the k planes) so GJK can test inner
  // nodes too. Off by default: measured, the clipping costs ~10x the rest of the build and GJK
  // on inner nodes loses to the slab tests on query time (bench_collide). Leaves always keep
  // their triangles' vertices, so GJK runs on leaf pairs either way.
  bool inner_vertices = false;
  // Embree's build quality for the topology. Measured (kcbp_bench_collide, k = 26): kLow (its
  // Morton builder) builds 20-25% faster; cold queries on resting contact are 0-28% slower (deep
  // overlaps up to 20%), queries from a candidate cache no slower (scene steps within 4%).
  enum class Quality { kLow, kMedium, kHigh };
  Quality quality = Quality::kMedium;
};

struct BvhStats {
  int nodes = 0, leaves = 0, depth = 0;
  double bytes_per_node = 0, build_ms = 0;
  double mean_node_vertices = 0;  // support points per node (leaf: its triangles' vertices)
  // Faces the build turned so that the winding is consistent and outward (the contacts read
  // inside from it): all of them for an inside-out mesh, the smaller area of a piece whose faces
  // disagreed. Pieces no winding makes consistent are counted and left as they are.
  int turned_faces = 0;
  bool inside_out = false;
  int inconsistent_pieces = 0, non_orientable_pieces = 0;
  int open_pieces_turned = 0;  // open pieces (with holes) turned as wholes: most of their faces faced inward by ray parity
};

class MeshBvh;  // defined in bvh.h; immutable once built

// Throws InputError naming mesh.name for a mesh it cannot use (no triangles, non-finite vertices,
// bad options). Zero-area triangles, duplicate vertices, open and non-manifold meshes are accepted.
std::shared_ptr<const MeshBvh> build_mesh_bvh(const TriMesh& mesh, const MeshBvhOptions& options);
BvhStats bvh_stats(const MeshBvh& bvh);

// MuJoCo's primitive geoms with MuJoCo's size conventions (geom_size).
enum class PrimitiveType { kSphere, kCapsule, kEllipsoid, kCylinder, kBox };
struct Primitive {
  PrimitiveType type = PrimitiveType::kSphere;
  glm::dvec3 size{0.0};  // sphere (r), capsule (r, half-length along z), ellipsoid (rx, ry, rz),
                         // cylinder (r, half-height along z), box (half-sizes)
};

// How BVH node pairs are culled; each level runs the ones before it first. For benchmarks.
enum class NodeTest {
  kSphere,  // bounding spheres only
  kSlabs,   // + the node boxes along A's axes, each node's box against the other's k slabs
            //   (two leaves: their oriented boxes instead)
  kGjk,     // + GJK between the two k-CBPs where both have support points (the default); leaf
            //   pairs skip it for per-triangle box tests, measured faster
};

struct CollideOptions {
  double margin = 0.0;    // report pairs closer than this; contacts have dist <= margin
  int max_contacts = 4;   // at most this many contacts after reduction (MuJoCo's cap), >= 1
  bool want_pairs = false;      // also list the intersecting triangle pairs (slower)
  bool boolean_only = false;    // stop at the first intersecting triangle pair (no contacts)
  NodeTest node_test = NodeTest::kGjk;  // added with the collision core
  // With a ContactMemory: while B has moved less than persist x the smaller shape's size relative
  // to A since the query that found the remembered contacts (and slowly), answer from them
  // (ContactMemory below) instead of querying; 0 queries every time.
  double persist = 0.0;
  // Mesh against mesh, with a ContactMemory: while the intersecting triangle pairs are the very
  // ones of the query that last generated the contacts, B has moved less than track x the
  // smaller shape's size relative to A since then, and every remembered contact is a vertex
  // inside the other mesh, the contacts are the remembered vertices measured again at this pose
  // (ContactMemory below: tracking) instead of generated afresh; 0 generates every time.
  double track = 0.0;
};

struct QueryStats {
  int node_tests = 0, triangle_tests = 0;
  int gjk_calls = 0;  // node tests that reached GJK
  bool from_candidate_cache = false;  // the query ran the candidates of a CandidateCache, no traversal
                                      // (or, with no node test at all, answered from its certificate of a pair apart)
  bool from_contact_memory = false;   // the contacts are a ContactMemory's, carried to this pose (CollideOptions::persist)
  bool tracked = false;               // the contacts are a ContactMemory's vertices, measured again (CollideOptions::track)
  int certified = 0;  // intersecting pairs of a CandidateCache's list known so by their certificate, without an exact test
};

struct CollideResult {
  bool intersect = false;               // some triangle pair intersects (or touches)
  std::vector<Contact> contacts;        // at most max_contacts, deepest first
  std::vector<std::pair<int32_t, int32_t>> pairs;  // intersecting triangles, with want_pairs
  QueryStats stats;
  // Added for temporal coherence: after a mesh-mesh query that is not boolean_only and finds no
  // contact, a proven lower bound on the distance between the two meshes (the least gap of
  // everything the query culled); 0 otherwise. While B's points move less than
  // separation - margin relative to A, the same query again finds no contact.
  double separation = 0.0;
};

// Temporal coherence for two shapes near or in contact (a Verlet list): the candidates that a
// query reached with its cull distances enlarged by `skin`, and the relative pose it ran at.
// Mesh-mesh: the triangle pairs that passed every box test, in the traversal's order. Mesh-
// primitive: the mesh's leaves the traversal reached, as (leaf, 0), and the primitive, whose
// size a list is only valid for.
// While B's points have moved less than `skin` relative to A since then, everything the plain
// query would test exactly is in the list (a pair culled at margin + skin cannot come within the
// margin), so the query runs those candidates alone, in the same order: the result is the plain
// query's, bit for bit (only `stats` and the `separation` bound, valid either way, differ).
// Mesh-mesh pairs apart also keep a certificate: a query that found no contact proved a lower
// bound on their distance (CollideResult::separation); while B's points have since moved less
// than that bound less the margin, the answer is again no contact, given without a query.
// One cache per ordered pair of shapes; the caller keeps it with the pair and must not hand it
// another pair's BVHs (it checks their addresses, which a new BVH may reuse once the old one is
// freed).
struct CandidateCache {
  const MeshBvh* a = nullptr;
  const MeshBvh* b = nullptr;
  Primitive primitive;
  glm::dmat3 rotation{1.0};       // B in A's frame when the list was made
  glm::dvec3 translation{0.0};
  glm::dmat3 last_rotation{1.0};  // ... and at the last query (its motion per query sizes the skin)
  glm::dvec3 last_translation{0.0};
  double margin = -1, skin = 0;
  std::vector<std::pair<uint32_t, uint32_t>> candidates;  // (triangle of A, triangle of B) or (leaf, 0)
  std::vector<float> gaps;  // mesh-mesh: a lower bound on each candidate pair's distance when listed; a sphere's: on each leaf's
  // Mesh-mesh: per candidate, how many queries from the list found it apart, up to 2: the second
  // raises its gap to the exact distance it found (less the motion since listing). Likewise for
  // a pair found intersecting: the second time, its gap becomes -d, d > 0 a certificate that it
  // still intersects while B moves less than d (tri_tri_robustness) from that query's pose; each
  // later query from the list takes its motion since the one before off d and skips the pair's
  // exact test while some is left (last_rotation, last_translation: that pose); 2 where it had none.
  std::vector<uint8_t> measured;
  // Mesh-mesh: a wider list that new lists are cut from without a traversal (a Verlet list of
  // the Verlet list), for a slow pair: the pairs within margin + outer_skin (coherence.h,
  // outer_skin_for: four times a slow pair's skin) at the last traversal's pose, with each one's
  // plane gap then. Cut from while B has moved less than outer_skin - skin since; only a
  // traversal makes it, and clear() keeps it.
  std::vector<std::pair<uint32_t, uint32_t>> outer;
  std::vector<float> outer_gaps;
  const MeshBvh* outer_a = nullptr;
  const MeshBvh* outer_b = nullptr;
  double outer_margin = -1, outer_skin = 0;  // outer_skin 0: no outer list; -1: this pair's was too long to keep, none is made
  glm::dmat3 outer_rotation{1.0};
  glm::dvec3 outer_translation{0.0};
  bool valid = false;    // the list above holds for a, b, margin (and primitive) at rotation, translation
  bool tracked = false;  // last_* hold the previous query's pose of this pair (for its motion per query)
  // The certificate of a mesh-mesh pair apart: the separation proven at that pose (B in A's frame).
  bool apart = false;
  double apart_separation = 0;
  glm::dmat3 apart_rotation{1.0};
  glm::dvec3 apart_translation{0.0};
  // Mesh-mesh: the pair's last query was answered by tracking (CollideOptions::track), so the next
  // one likely is too: only then are intersecting pairs certified (see `measured`), whose tests
  // the certificates then skip; where contacts are generated every step, each certified pair
  // is tested again for its segment anyway and the certificate is pure cost.
  bool last_tracked = false;
  void clear() { valid = false, candidates.clear(), gaps.clear(), measured.clear(); }
};

// The contacts a pair's last query kept, for its next query along the same motion: a resting
// contact then keeps its contact set from step to step. Without it the reduction picks the
// deepest candidate and spreads from there, and where several candidates are about as deep (a
// ball on a ring, a mug on a hook) which one is deepest changes with every tiny motion: the set
// alternated at most steps and the ball rocked at up to 0.02 rad/s. Given a memory, a query keeps,
// in the memory's order, the candidate nearest each remembered contact (within a hundredth of the
// smaller shape's size, and at least half as deep as the deepest candidate), fills up to the cap
// by spreading as the reduction does, and writes what it kept back (contact_memory.cc). The plain
// reduction decides instead where no kept contact is within 0.8 of the deepest depth (a contact
// that has moved, or a new, deeper one), where nothing remembered is found, where nothing
// penetrates, and with a cap of one. So a new contact region gets a contact from the spread while
// the cap has room, and otherwise once it is 1.25 times as deep as the deepest kept one.
// Unlike a CandidateCache this changes answers: they depend on the memory as well as the pose.
//
// Persistence (CollideOptions::persist > 0): the memory also holds the pose its contacts were
// found at, with their normals and distances. While B's points have moved less than persist x
// the smaller shape's size relative to A since then, and less than a tenth of that since the
// last query, with the same margin and cap and at least two contacts remembered, the query is
// not run: each remembered contact is carried to the new pose as a persistent contact manifold
// does (Bullet's refreshContactPoints, PhysX's PCM): its point on A and its point on B move with
// their shapes, its normal with A, and its distance changes by their relative motion along the
// normal (between meshes, a vertex's ray depth by that motion across the face the ray exits; a set
// of contacts on one normal whose exit faces lie off it, a curved patch, is carried only within a
// tenth of the tolerance: contact_memory.cc). Exact to first order in the motion; what it misses
// is a contact that a fresh query would add, no deeper than persist x size, and the turn of a
// curved contact's normal within the tolerance (contact_memory.cc: why one contact is never
// carried).
//
// Tracking (CollideOptions::track > 0, mesh against mesh): the memory also holds a fingerprint of
// the intersecting triangle pairs and the pose at the query that last generated its contacts
// from scratch. A later query finds its intersecting pairs as always; where they are the same
// pairs, B has moved less than track x the smaller size since that generation, and each of two
// or more remembered contacts is a vertex inside the other mesh, each contact is that vertex
// measured again: its ray along the remembered normal to the other surface, at this pose, must
// leave that surface through a face turned along the ray (the vertex is still inside). Its depth
// and point are exact for that vertex and normal; what it leaves out is a vertex that has since
// become deeper than the remembered ones (the deepest at the generation: depths change with the
// motion, and faster only where a ray grazes a surface) and the turn of the thinnest normal
// within the motion. Any other case generates afresh.
struct ContactMemory {
  static constexpr int kMax = 8;  // contacts remembered (MuJoCo's mesh caps are 4 and 5)
  int count = 0;
  glm::dvec3 in_a[kMax];  // each contact's point in A's frame ...
  glm::dvec3 in_b[kMax];  // ... and in B's: it is matched at their midpoint at the new pose
  // As found (A's frame), for persistence:
  glm::dvec3 normal[kMax];
  double dist[kMax] = {};
  int32_t tri_a[kMax] = {}, tri_b[kMax] = {};
  int32_t vert_a[kMax] = {}, vert_b[kMax] = {};  // Contact::vert_a, vert_b: the next query keeps these vertices inside where they still are
  bool posed = false;       // the fields below hold the query that found the contacts
  glm::dmat3 rotation{1.0};  // B in A's frame then
  glm::dvec3 translation{0.0};
  glm::dmat3 last_rotation{1.0};  // B in A's frame at the last query, answered from the memory or not
  glm::dvec3 last_translation{0.0};
  double margin = 0;
  int max_contacts = 0;
  bool generated = false;    // the fields below hold the query that last generated contacts (tracking)
  uint64_t pair_set = 0;     // its intersecting triangle pairs' fingerprint (detail::pair_set_fingerprint)
  glm::dmat3 generated_rotation{1.0};  // B in A's frame then
  glm::dvec3 generated_translation{0.0};
};

// Returns the number of contacts. A non-finite pose gives no contacts and throws InputError.
// With `cache` (ignored by boolean_only queries), see CandidateCache; with `memory`, see
// ContactMemory (read, then overwritten with this query's contacts; emptied by a boolean query).
int collide(const MeshBvh& a, const Pose& pose_a, const MeshBvh& b, const Pose& pose_b,
            const CollideOptions& options, CollideResult& out_result, CandidateCache* cache = nullptr,
            ContactMemory* memory = nullptr);
int collide(const MeshBvh& a, const Pose& pose_a, const Primitive& b, const Pose& pose_b,
            const CollideOptions& options, CollideResult& out_result, CandidateCache* cache = nullptr,
            ContactMemory* memory = nullptr);

// A mesh against a plane: the plane z = 0 of pose_plane's frame, solid below (its -z side) and
// unbounded, as MuJoCo's plane geom. Contacts are A's vertices within the margin of the plane
// (the deepest point of a mesh against a half-space is a vertex), at the middle between vertex
// and plane, normal from A into the plane (minus the plane's z axis), reduced as for the other
// queries and kept by `memory` where given. No candidate cache: the traversal is a box test per
// node along one direction.
int collide_plane(const MeshBvh& a, const Pose& pose_a, const Pose& pose_plane, const CollideOptions& options,
                  CollideResult& out_result, ContactMemory* memory = nullptr);

}  // namespace kcbp
