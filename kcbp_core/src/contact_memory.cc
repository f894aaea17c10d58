// The contact set a pair keeps from one query to the next (kcbp/collide.h: ContactMemory).
//
// Where many candidates are about equally deep (a ball seated on a ring, a bowl nested in a bowl,
// a nut on its threads), the plain reduction's first pick, the deepest, moves from candidate to
// candidate with every micrometre of motion, and the spread that follows from it changes the whole
// set: MuJoCo then gets another set of 4 contacts at most steps, and the object rocks. Here the
// set carries over: each remembered contact takes the candidate nearest to where it is now (its
// points in A's and B's frames, both moved to the new pose: their midpoint), if that candidate is
// at least half as deep as the deepest, and the rest of the cap is filled by the reduction's
// spread. Where no kept contact is within 0.8 of the deepest depth (the contact has moved, or a
// deeper one has appeared), the plain reduction decides, and its deepest-first choice starts a
// new memory.
//
// Measured (1000 steps after 5 s, contact sets compared at 0.1 mm, memory off / on): the mesh ball
// on the torus ring changed its set at 554 / 0 steps, |qvel| median 7.8e-3 / 5e-4; the mug on its
// hook 309 / 3; the bowl stack 337 / 216 (its upper bowl rocks between two poses whose candidates
// differ: one vertex 0.6 mm deep comes and goes); the nut on its bolt 18 / 52 (|qvel| max 7e-2 /
// 6e-3). The price: the ball rocks longer while it settles (up to 0.07 rad/s in its first seconds
// against 0.045).
// The memory also feeds the next mesh-mesh query itself (mesh_contacts.cc): the vertices its
// contacts measured stay inside while they are, and its normals stay while about as thin, which
// brought the bowl stack and the ball on the ring to rest (the vertex that came and went above).
// Tried and dropped: thresholds relative to each patch's own deepest, or a check that every patch
// about as deep as the deepest keeps a contact (the ball's set then changed at 70 and 590 of 1000
// steps); keeping every remembered contact however shallow and swapping the deepest candidate in
// for the kept one nearest to it (the ball rocked at 0.8 rad/s); remembering the shallow contacts
// the spread added as well (the ball's set changed at 374 of 1000); no memory while the pair moves
// more than 1e-5 or 1e-4 of its size a step (worse at rest); the deepest candidate always first,
// then the remembered ones (the ball stopped dead, |qvel| 4e-6, but the nut fell through its
// bolt's threads: one helical patch, its support lost).
#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include "coherence.h"
#include "collide_internal.h"

namespace kcbp::detail {
namespace {

constexpr double kReach = 0.01;      // how far a remembered contact may have moved, in units of the smaller shape's size
constexpr double kKeptDepth = 0.5;   // a remembered contact holds on candidates at least this fraction of the deepest's depth
constexpr double kDeepEnough = 0.8;  // the kept set must hold a contact at least this fraction of the deepest's depth
// Persistence: a query carries the memory only while the pair moved less than this fraction of
// the tolerance since the last query (see persisted_contacts).
constexpr double kPersistStep = 0.1;

// A remembered normal that is one (the memory may come from a state set by hand, holding anything;
// false for NaN and infinities too).
bool unit_normal(const glm::dvec3& n) { return std::abs(glm::dot(n, n) - 1) < 1e-9; }

// Persistence between meshes. A contact that measured a vertex inside the other mesh has its
// depth from a ray along the patch normal n to the face it exits (tri_a for B's vertex, tri_b
// for A's). The chord then changes with the motion d of B at the contact as d.m / n.m, m that
// face's normal (A's frame): the plane it ends on moves, or the vertex moves against it. Carried
// along n alone (d.n, exact for a closest-point contact, whose normal is the face's) the depth
// was wrong to first order wherever n is not the face's normal: the nut's patch normal lies along
// its bolt's axis and its flanks 60 degrees off it, so a sideways motion within the tolerance left
// the carried depths as they were where the next query found them changed by 1.7 times that
// motion. (That alone did not stop the nut rocking: one_curved_normal below did.) m for any other
// contact is n.
glm::dvec3 exit_normal(const ContactMemory& memory, int k, const RelativePose& f, const MeshBvh& a, const MeshBvh& b) {
  const glm::dvec3& n = memory.normal[k];
  if (memory.vert_b[k] >= 0 && memory.vert_a[k] < 0) {
    const int32_t t = memory.tri_a[k];
    return t >= 0 && static_cast<size_t>(t) < a.triangles.size() ? a.triangle_normals[t] : glm::dvec3(0.0);
  }
  if (memory.vert_a[k] >= 0 && memory.vert_b[k] < 0) {
    const int32_t t = memory.tri_b[k];
    return t >= 0 && static_cast<size_t>(t) < b.triangles.size() ? f.rotation * b.triangle_normals[t] : glm::dvec3(0.0);
  }
  return n;
}

// Every contact on one normal that some of their exit faces lie well off (a curved patch: the nut's
// helical flanks, 60 degrees off its normal along the bolt's axis). Like a lone contact, such a set
// is held sideways only by its normal's turn, which a carried contact lacks: carried within the
// tolerance, the nut drifted and was jolted back at each query, rocking at |w| 5e-3 rad/s and
// turning down its thread by 0.1 degrees a second, where queried at every step it came to rest by
// 0.5 s. Such a set is carried within a tenth of the tolerance in all (kCurvedTolerance; at 0.3
// the nut began to rock again after 5 s), its motion per query held to the usual tenth of the
// whole tolerance (held to a tenth of its own, the resting nut was queried at half its steps, 1.1
// ms a step against 0.2 ms). Contacts on several normals (the ball on the torus ring: the ring's
// axis and 53 degrees) or on the faces' own (a flat contact) restore through their depths, and
// keep the whole tolerance.
constexpr double kCurvedExit = 0.985;  // cos 10 degrees
constexpr double kCurvedTolerance = 0.1;
bool one_curved_normal(const ContactMemory& memory, int count, const glm::dvec3 exits[]) {
  const glm::dvec3& n = memory.normal[0];
  bool off = false;
  for (int k = 0; k < count; ++k) {
    if (!(glm::dot(memory.normal[k], n) > 1 - 1e-12)) return false;
    off = off || !(std::abs(glm::dot(exits[k], n)) > kCurvedExit);  // A's exits (B's faces) face against n
  }
  return off;
}

// A ray leaving a face this obliquely (84 degrees) or more has a depth too sensitive to the motion
// to carry (a zero-area face, normal zero, too): the query measures it again.
constexpr double kLeastExitCosine = 0.1;

}  // namespace

bool remembered_contacts(const std::vector<ContactCandidate>& cands, int max_contacts, double spacing,
                         const RelativePose& f, double size, const ContactMemory& memory, std::vector<Contact>& out) {
  if (memory.count <= 0 || max_contacts < 2 || cands.empty()) return false;
  double deepest = INFINITY;
  for (const auto& c : cands) deepest = std::min(deepest, c.contact.dist);
  if (!(deepest < 0)) return false;  // nothing penetrates: the nearest points are the answer
  const double reach2 = (kReach * size) * (kReach * size);
  std::vector<uint32_t> kept;
  std::vector<char> used(cands.size(), 0);
  for (int k = 0; k < std::min(memory.count, ContactMemory::kMax) && static_cast<int>(kept.size()) < max_contacts; ++k) {
    const glm::dvec3 now = 0.5 * (memory.in_a[k] + f.apply(memory.in_b[k]));
    int best = -1;
    double best_d2 = reach2;
    for (uint32_t j = 0; j < cands.size(); ++j) {
      if (used[j] || !(cands[j].contact.dist <= kKeptDepth * deepest)) continue;
      const glm::dvec3 d = cands[j].contact.pos - now;
      if (glm::dot(d, d) < best_d2) best_d2 = glm::dot(d, d), best = static_cast<int>(j);
    }
    if (best >= 0 && !near_any(cands, kept, best, spacing)) kept.push_back(best), used[best] = 1;
  }
  if (std::none_of(kept.begin(), kept.end(), [&](uint32_t j) { return cands[j].contact.dist <= kDeepEnough * deepest; })) return false;
  spread_contacts(cands, deepest_first(cands), max_contacts, spacing, kept);
  std::sort(kept.begin(), kept.end(), [&](uint32_t i, uint32_t j) { return deeper_contact(cands[i].contact, cands[j].contact); });
  out.clear();
  for (uint32_t i : kept) out.push_back(cands[i].contact);
  return true;
}

// Persistence. A carried contact keeps its normal: the restoring force that a curved contact
// gets from its normal turning as the shapes roll or slide is missing until the next query, so
// within the tolerance the pair moves as over a flat. Three rules keep that from driving motion
// (measured at rest, 1000 steps from 5 s, tolerance 3e-5):
// - At least two contacts. A lone contact's only restoring force is its normal's turn: the sphere
//   in the bowl rocked across the tolerance at |qvel| 1.8e-4 against 1.9e-7 when its one contact
//   was carried. Two or more contacts with different normals restore through their depths.
// - The pair moved less than a tenth of the tolerance since the last query (a slow pair, not one
//   crossing the tolerance in a few steps). Without it the ball on the ring kept rocking across
//   it at |qvel| 2e-2 (8.6e-4 queried every step); with it 1.3e-5.
// - A tolerance of a few 1e-5 of the smaller size (plugin default 3e-5): from 1e-4 the ball on
//   the ring rocked at 2e-3 and queried more often than at 3e-5.
// Measured step at rest, queried every step / carried (tolerance 3e-5): ball on ring 58 / 4.7 us,
// nut on bolt 1916 / 92 us, mug on peg 10.9 / 5.0 us; the bowl stack keeps moving (no gain).
bool persisted_contacts(ContactMemory* memory, const CollideOptions& o, const Pose& pose_a, const RelativePose& f,
                        double reach, double size, CollideResult& out, const MeshBvh* a, const MeshBvh* b) {
  if (!memory || !(o.persist > 0) || o.boolean_only || o.want_pairs) return false;
  if (!memory->posed || memory->count <= 1 || memory->margin != o.margin || memory->max_contacts != o.max_contacts) return false;
  const int count = std::min(memory->count, ContactMemory::kMax);
  glm::dvec3 exits[ContactMemory::kMax];  // each contact's exit face normal (exit_normal), or its own normal
  for (int k = 0; k < count; ++k) exits[k] = a && b ? exit_normal(*memory, k, f, *a, *b) : memory->normal[k];
  const double tolerance = o.persist * size * (one_curved_normal(*memory, count, exits) ? kCurvedTolerance : 1.0);
  if (!(motion_bound(reach, memory->rotation, memory->translation, f.rotation, f.translation) <= tolerance)) return false;
  if (!(motion_bound(reach, memory->last_rotation, memory->last_translation, f.rotation, f.translation) <= kPersistStep * o.persist * size)) return false;
  // The memory is the caller's state (the plugin's plugin_state, which mj_setState may fill with
  // anything): carried only where every contact is one a query could have found: finite, a unit
  // normal, a distance within the smaller size (plus the margin), its two points within that size
  // of each other and its point on B within B's reach (a contact 1e300 deep, or that far away,
  // made MuJoCo's accelerations blow up).
  for (int k = 0; k < count; ++k) {
    const glm::dvec3 &on_a = memory->in_a[k], &in_b = memory->in_b[k], &n = memory->normal[k];
    const bool sane = std::abs(memory->dist[k]) <= size + o.margin && unit_normal(n) && glm::length(in_b) <= reach + size &&
                      glm::length(f.apply(in_b) - on_a) <= size;  // false for NaN and infinities too
    if (!sane) return false;
    if (!(std::abs(glm::dot(exits[k], n)) >= kLeastExitCosine)) return false;
  }
  memory->last_rotation = f.rotation, memory->last_translation = f.translation;
  out.contacts.clear();
  for (int k = 0; k < count; ++k) {
    // The contact's point on A stays put in A's frame; its point on B moves with B. Their offset
    // along the normal is the change in distance (zero at the pose they were found at).
    const glm::dvec3 on_a = memory->in_a[k], on_b = f.apply(memory->in_b[k]);
    Contact c;
    c.normal = memory->normal[k];
    // A ray's depth: its chord from the vertex along the normal to the face it exits, which
    // moves with that face's plane (exit_normal).
    c.dist = memory->dist[k] + (a && b ? glm::dot(on_b - on_a, exits[k]) / glm::dot(c.normal, exits[k]) : glm::dot(on_b - on_a, c.normal));
    if (!(c.dist <= o.margin)) continue;  // moved out of the margin
    c.pos = 0.5 * (on_a + on_b);
    c.tri_a = memory->tri_a[k], c.tri_b = memory->tri_b[k];
    c.vert_a = memory->vert_a[k], c.vert_b = memory->vert_b[k];
    out.contacts.push_back(c);
  }
  std::sort(out.contacts.begin(), out.contacts.end(), deeper_contact);
  for (const Contact& c : out.contacts) out.intersect = out.intersect || c.dist <= 0;
  to_world(out.contacts, pose_a);
  out.stats.from_contact_memory = true;
  return true;
}

uint64_t pair_set_fingerprint(const std::vector<IntersectPair>& pairs) {
  uint64_t h = 0x9e3779b97f4a7c15ull ^ pairs.size();
  for (const IntersectPair& p : pairs) {  // a 64-bit mix per pair (splitmix64's finaliser)
    h ^= (static_cast<uint64_t>(p.ta) << 32) | p.tb;
    h ^= h >> 30, h *= 0xbf58476d1ce4e5b9ull;
    h ^= h >> 27, h *= 0x94d049bb133111ebull;
    h ^= h >> 31;
  }
  return h;
}

// Tracking. Why the same intersecting pairs: the region of B's vertices inside A is bounded by the
// intersection curve, which runs through exactly those triangle pairs; while they stay the same
// and the motion is small, the region holds the same vertices, and the remembered ones (the
// deepest and the spread, as generated) stay about the deepest. Each is checked all
// the same: its ray must leave the other mesh (a first hit on a face turned along the ray can only
// come from inside a closed mesh), and reach no farther than its last depth allows for the
// motion; any failure generates afresh.
bool tracked_contacts(const MeshBvh& a, const MeshBvh& b, const RelativePose& f, const Pose& pose_a, const CollideOptions& o,
                      uint64_t pair_set, double reach, double size, ContactMemory* memory, CollideResult& out) {
  if (!memory || !(o.track > 0) || o.boolean_only || o.want_pairs) return false;
  if (!memory->generated || memory->pair_set != pair_set || memory->count < 2 || memory->count > ContactMemory::kMax) return false;
  if (memory->margin != o.margin || memory->max_contacts != o.max_contacts) return false;
  const double motion = motion_bound(reach, memory->generated_rotation, memory->generated_translation, f.rotation, f.translation);
  if (!(motion <= o.track * size)) return false;
  const glm::dmat3 rt = glm::transpose(f.rotation);
  Contact found[ContactMemory::kMax];
  const int count = memory->count;
  for (int k = 0; k < count; ++k) {
    const bool of_b = memory->vert_b[k] >= 0;
    if (of_b == (memory->vert_a[k] >= 0) || !(memory->dist[k] < 0 && -memory->dist[k] <= size)) return false;  // a vertex of one side, inside
    const glm::dvec3& n = memory->normal[k];
    if (!unit_normal(n)) return false;
    const double t_max = 2 * -memory->dist[k] + 4 * motion + 1e-6 * size;
    int32_t hit = -1;
    Contact& c = found[k];
    c.normal = n;
    if (of_b) {  // B's vertex inside A: exit A along +n
      const auto v = static_cast<uint32_t>(memory->vert_b[k]);
      if (v >= b.vertices.size()) return false;
      const glm::dvec3 p = f.apply(b.vertices[v]);
      const double t = ray_cast(a, p, n, t_max, &hit, memory->tri_a[k]);
      if (t < 0 || hit < 0 || !(glm::dot(a.triangle_normals[hit], n) > 0)) return false;
      c.pos = p + n * (0.5 * t), c.dist = -t, c.tri_a = hit, c.vert_b = memory->vert_b[k];
    } else {  // A's vertex inside B: exit B along -n, cast in B's frame
      const auto v = static_cast<uint32_t>(memory->vert_a[k]);
      if (v >= a.vertices.size()) return false;
      const glm::dvec3 p = a.vertices[v], exit_b = rt * -n;
      const double t = ray_cast(b, f.apply_inverse(p), exit_b, t_max, &hit, memory->tri_b[k]);
      if (t < 0 || hit < 0 || !(glm::dot(b.triangle_normals[hit], exit_b) > 0)) return false;
      c.pos = p - n * (0.5 * t), c.dist = -t, c.tri_b = hit, c.vert_a = memory->vert_a[k];
    }
  }
  out.contacts.assign(found, found + count);
  std::sort(out.contacts.begin(), out.contacts.end(), deeper_contact);
  remember_contacts(out.contacts, f, o, *memory);  // as a generating query leaves it, its generation kept
  to_world(out.contacts, pose_a);
  out.intersect = true;
  out.stats.tracked = true;
  return true;
}

}  // namespace kcbp::detail
