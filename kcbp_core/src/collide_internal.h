// Shared by the collision sources; not installed. Every query runs in A's frame: B's points map
// there by x_A = rotation * x_B + translation.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "kcbp/bvh.h"
#include "kcbp/contacts.h"
#include "kcbp/triangle_tests.h"

namespace kcbp::detail {

struct RelativePose {
  glm::dmat3 rotation{1.0};  // B's frame to A's
  glm::dvec3 translation{0.0};
  glm::dvec3 apply(const glm::dvec3& x) const { return rotation * x + translation; }
  glm::dvec3 apply_inverse(const glm::dvec3& x) const { return glm::transpose(rotation) * (x - translation); }
};

// Throws InputError (naming `what`) when a pose is not finite; returns B relative to A.
RelativePose relative_pose(const Pose& a, const Pose& b, const char* what);

inline Tri triangle(const MeshBvh& m, uint32_t t) {
  const auto& i = m.triangles[t];
  return {{m.vertices[i[0]], m.vertices[i[1]], m.vertices[i[2]]}};
}
inline Tri triangle(const MeshBvh& m, uint32_t t, const RelativePose& f) {
  const auto& i = m.triangles[t];
  return {{f.apply(m.vertices[i[0]]), f.apply(m.vertices[i[1]]), f.apply(m.vertices[i[2]])}};
}

struct IntersectPair {
  uint32_t ta, tb;
  glm::dvec3 p, q;  // A frame: the triangles' intersection segment
};
struct NearPair {
  uint32_t ta, tb;
  glm::dvec3 pa, pb;  // A frame: closest points
  double dist;
};

// First hit of the ray o + t d (mesh frame, d unit), 0 <= t <= t_max, with the mesh's surface; negative
// when none. out_triangle gets the triangle hit. near_triangle, a triangle of m near where the hit
// is expected (or -1): the search starts at its leaf, for the same answer sooner.
double ray_cast(const MeshBvh& m, const glm::dvec3& o, const glm::dvec3& d, double t_max, int32_t* out_triangle = nullptr,
                int32_t near_triangle = -1);

// Contact candidates (A frame) from the intersecting pairs of a mesh-mesh query.
// `memory` (or null): the pair's contacts from its last query, whose vertices stay inside where
// they still are (see inside_vertices in mesh_contacts.cc).
void penetration_candidates(const MeshBvh& a, const MeshBvh& b, const RelativePose& f,
                            const std::vector<IntersectPair>& pairs, std::vector<ContactCandidate>& out,
                            const ContactMemory* memory = nullptr);

// Per intersecting pair (same index): its curve's length and B's face normal in A's frame, computed
// once per query for the steps of penetration_candidates that each need them.
struct PairGeometry {
  std::vector<double> length;
  std::vector<glm::dvec3> normal_b;
};

// Lens points measured per direction by thinnest_direction (chosen in patch_normal.cc); its caller
// subsamples the lens evenly, keeping fewer than twice this.
constexpr size_t kMaxLensPoints = 512;

// The patch normal (A frame, from A to B): among `mean_normal` and the face normals of the patch's
// cut triangles, the direction along which the lens points (the local intersection) are thinnest;
// *out_width gets that thickness; `remembered` (the normals of the pair's last contacts, or none)
// keep their place while about as thin. See patch_normal.cc.
glm::dvec3 thinnest_direction(const MeshBvh& a, const std::vector<IntersectPair>& pairs, const PairGeometry& geometry,
                              const std::vector<uint32_t>& patch, const std::vector<glm::dvec3>& lens,
                              const glm::dvec3& mean_normal, double* out_width, const std::vector<glm::dvec3>& remembered);

// The separating axis test over a small patch whose two sides are convex near it (convex_patch.cc):
// the least overlap (A to B) among its cut faces' normals and the cross products of its cut edges
// that build a face of the Minkowski difference, against `current` (the lens's normal). False
// where the patch is too large, not convex near it, no axis overlaps less than `current` or the
// best one does not penetrate.
struct ConvexPatchAxis {
  glm::dvec3 normal{0.0};      // A to B, unit
  double overlap = 0;          // how far B must move along normal to clear A
  double current_overlap = 0;  // the same along `current`
  bool edge_edge = false;      // normal is two edges' cross product ...
  glm::dvec3 point{0.0};       // ... and this is midway between their closest points,
  int32_t tri_a = -1, tri_b = -1;  // on a triangle of each beside its edge
};
// The patch's features: its cut faces, and the faces around the vertices of each side inside the
// other (welded; `inside_a`, `inside_b`), whose edges the cut faces miss where an edge lies inside
// the lens (a sphere's facet edge under a cylinder's).
struct PatchFeatures {
  const std::vector<IntersectPair>* pairs;
  const std::vector<uint32_t>* patch;
  const std::vector<uint32_t>* inside_a;
  const std::vector<uint32_t>* inside_b;
};
bool convex_patch_axis(const MeshBvh& a, const MeshBvh& b, const RelativePose& f, const PatchFeatures& features,
                       const glm::dvec3& current, ConvexPatchAxis* out);
// Whether the axis's overlap is the real one: B moved out along it by a little less still cuts A
// (on a piece of a non-convex surface it can be the pieces' hulls' overlap, larger).
bool convex_patch_tight(const MeshBvh& a, const MeshBvh& b, const RelativePose& f, const PatchFeatures& features,
                        const ConvexPatchAxis& axis);

// Whether candidate i lies within `spacing` of a kept one (the same point).
bool near_any(const std::vector<ContactCandidate>& candidates, const std::vector<uint32_t>& kept, uint32_t i, double spacing);
// The candidates' indices deepest first (kcbp/contacts.h: deeper_contact).
std::vector<uint32_t> deepest_first(const std::vector<ContactCandidate>& candidates);
// Adds to `kept` the candidate farthest from everything kept (ties to the earlier in `order`)
// until max_contacts, or until only candidates within `spacing` of a kept one remain: the spread
// step of the reduction (contact_reduce.cc), which keeps a capped set spanning the contact area.
void spread_contacts(const std::vector<ContactCandidate>& candidates, const std::vector<uint32_t>& order, int max_contacts,
                     double spacing, std::vector<uint32_t>& kept);

// Empties a result for a new query: no contacts or pairs, zero stats and separation (a result
// reused from a mesh-mesh query must not keep that query's separation bound).
void clear_result(CollideResult& out);

// Throws InputError (naming `what`) for a negative or non-finite margin or persist, or a cap under one.
void check_options(const CollideOptions& o, const char* what);

// Writes the reduced contacts of `candidates` (A frame) into result in the world frame. With a
// memory (kcbp/collide.h: ContactMemory), the remembered contacts first where they still hold
// (`size`: the smaller shape's, which scales the matching distance), then the memory is
// overwritten with the result.
void finish_contacts(const std::vector<ContactCandidate>& candidates, const Pose& pose_a, const CollideOptions& o,
                     double spacing, CollideResult& result, const RelativePose& f, double size, ContactMemory* memory);

// Contacts from A's frame into the world's (pose_a: A's pose).
void to_world(std::vector<Contact>& contacts, const Pose& pose_a);

// Overwrites the memory with these contacts (A frame) found at pose f with options o.
void remember_contacts(const std::vector<Contact>& contacts, const RelativePose& f, const CollideOptions& o, ContactMemory& memory);

// The contacts of a ContactMemory still held by `candidates` (A frame), filled up to the cap by
// spreading, deepest first, into out (A frame); false where the plain reduction must decide (see
// ContactMemory). contact_memory.cc.
bool remembered_contacts(const std::vector<ContactCandidate>& candidates, int max_contacts, double spacing,
                         const RelativePose& f, double size, const ContactMemory& memory, std::vector<Contact>& out);

// Persistence (CollideOptions::persist, kcbp/collide.h: ContactMemory): where the memory holds
// contacts found at a pose from which B's points within `reach` of B's origin have since moved
// less than o.persist x size, with the same margin and cap, writes them carried to pose f into
// out (world frame) and returns true. Mesh against mesh (a and b given), a contact that measured a
// vertex inside the other mesh by a ray has its depth carried as that ray's. contact_memory.cc.
bool persisted_contacts(ContactMemory* memory, const CollideOptions& o, const Pose& pose_a, const RelativePose& f,
                        double reach, double size, CollideResult& out, const MeshBvh* a = nullptr, const MeshBvh* b = nullptr);

// Tracking (CollideOptions::track, kcbp/collide.h: ContactMemory). A fingerprint of the
// intersecting triangle pairs, in their order; then, where the memory's contacts may be tracked
// at pose f (the same fingerprint, B within o.track x size of the pose that generated them, each
// a vertex still inside the other mesh), writes them measured again into out (world frame) and
// the memory, and returns true. contact_memory.cc.
uint64_t pair_set_fingerprint(const std::vector<IntersectPair>& pairs);
bool tracked_contacts(const MeshBvh& a, const MeshBvh& b, const RelativePose& f, const Pose& pose_a, const CollideOptions& o,
                      uint64_t pair_set, double reach, double size, ContactMemory* memory, CollideResult& out);

}  // namespace kcbp::detail
