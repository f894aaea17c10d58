// Penetration contacts between two meshes, from their intersecting triangle pairs.
//
// The intersection curves split into patches (pairs joined when they share a triangle: a curve
// steps from pair to pair through a shared triangle). Per patch:
//   region  the vertices of B inside A: seeds are the vertices of B's cut triangles on A's inner
//           side of the cut, then a flood over B's (welded) vertex adjacency that stops at cut
//           triangles, since an edge can only cross A's surface inside a cut triangle; and the
//           same for A's vertices inside B;
//   normal  the gradient of the overlap volume from the inside vertices' areas (overlap_gradient);
//           where no vertex is inside (or the gradient cancels), the curve-length-weighted mean
//           of n_A - n_B (outward face normals; A to B);
//   depth   per inside vertex, a ray along the patch normal to the other surface (the exit):
//           contact at the middle of that chord, distance minus its length.
// Vertex depths grow from zero as a vertex enters, so contacts change continuously with pose. A
// patch with no vertex inside (two large faces crossing) gives contacts at the curve's segment
// midpoints, as deep as the lens is thick along the normal.
// The normal is then refined: the thinnest direction of the patch's lens (patch_normal.cc).
// With the pair's contact memory, both the region and the normal have hysteresis: vertices the
// last contacts measured stay inside while the exact test says so, and a normal they had stays
// while the lens along it is about as thin (penetration_candidates).
#include <algorithm>
#include <cmath>
#include <numeric>

#include <glm/geometric.hpp>

#include "collide_internal.h"
#include "thread_scratch.h"

namespace kcbp::detail {
namespace {

constexpr size_t kMaxFlood = 4096;      // inside vertices explored per side and patch
constexpr size_t kRaysPerSide = 24;     // rays cast per side and patch (deepest half, spread half)
constexpr double kAxisMargin = 0.02;    // the separating axis replaces the lens's normal where it overlaps this much less
// An edge-edge axis needs less: at 2%, cylinder24-sphere400's misses were all edge-edge axes that
// the test had found (its overlap the exact one) but 0.5-2% under the lens's (python -m
// kcbp.compare --suite convex --exact, 200 poses: 135 of 155 at 2%, 148 at 0.5%; sphere400-box
// 151 and 153; the scenes' trajectories over 1.5 s the same bit for bit).
constexpr double kEdgeAxisMargin = 0.005;
constexpr size_t kMaxInsideForAxis = 64;  // inside vertices per side whose faces the separating axis test takes

uint32_t find(std::vector<uint32_t>& p, uint32_t i) {
  while (p[i] != i) p[i] = p[p[i]], i = p[i];
  return i;
}

// Membership marks over a mesh's vertices or triangles that clear in O(1): an entry is set when
// it holds the current generation. Replaces sorted lists with binary search and hash sets, the
// hot spots of this file; one per thread (thread_local below), so queries on different threads
// never share one.
struct Marks {
  std::vector<uint32_t> gen_of;
  std::vector<uint32_t> value;  // per entry, valid while marked
  uint32_t gen = 0;
  void clear(size_t n) {
    if (gen_of.size() < n) gen_of.resize(n, 0), value.resize(n, 0);
    if (++gen == 0) std::fill(gen_of.begin(), gen_of.end(), 0), gen = 1;  // wrapped: every entry unmarked
  }
  bool has(uint32_t i) const { return gen_of[i] == gen; }
  bool insert(uint32_t i) {  // true when i was not marked
    if (gen_of[i] == gen) return false;
    gen_of[i] = gen;
    return true;
  }
};

// Whether a vertex lies inside the other mesh, exactly: by the side of its nearest crossing.
// Within one of the vertex's cut triangles, the segment from the vertex to the nearest point c of
// that triangle's crossings with the other surface meets the surface at c alone, so the vertex is
// on the side of the other mesh's triangle there. Where c lies on an edge of the other mesh shared
// by two cut triangles that disagree, the edge's convexity decides (convex: inside both planes;
// reflex: inside either). Fed the vertex's crossings one by one (add), in its own mesh's frame.
struct NearestCrossing {
  double d2 = INFINITY;   // squared distance to the nearest crossing so far
  glm::dvec3 at{0.0};     // that crossing point
  glm::dvec3 normal{0.0}; // the other mesh's face normal there
  int inside = -1;        // -1 until a crossing was added
  // p0, p1: a crossing segment of a triangle through vertex w; n: the other mesh's face normal
  // along it, `other` that face's corners, all in w's frame.
  void add(const glm::dvec3& w, const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& n, const glm::dvec3 other[3], double tie) {
    if (n == glm::dvec3(0.0)) return;  // a zero-area face has no side
    const glm::dvec3 e = p1 - p0;
    const double ee = glm::dot(e, e);
    const double s = ee > 0 ? std::clamp(glm::dot(w - p0, e) / ee, 0.0, 1.0) : 0.0;  // ee > 0 guards
    const glm::dvec3 c = p0 + e * s;
    const double dist2 = glm::dot(w - c, w - c);
    const int in = glm::dot(n, w - c) < 0 ? 1 : 0;
    if (dist2 < d2 - tie) {
      d2 = dist2, at = c, normal = n, inside = in;
    } else if (dist2 <= d2 + tie && in != inside) {
      double bend = 0;  // the corner of this face farthest from the nearest face's plane
      for (int k = 0; k < 3; ++k)
        if (std::abs(glm::dot(normal, other[k] - at)) > std::abs(bend)) bend = glm::dot(normal, other[k] - at);
      inside = bend < 0 ? 0 : 1;  // bends below the first plane: a convex edge
      d2 = std::min(d2, dist2);
    }
  }
};

// A vertex of one mesh inside the other: its (welded) index, its A-frame position, and a triangle
// of the other mesh cut next to it (where its flood started), from whose leaf its ray cast starts.
struct InsideVertex {
  uint32_t v;
  glm::dvec3 pos;
  uint32_t near;
};

struct PickScratch {
  std::vector<uint32_t> order, kept;
  std::vector<double> x, y, z, d2;
  std::vector<InsideVertex> out;
};

struct Scratch {
  PickScratch picking;
  Marks cut_a, cut_b;  // welded vertices of the cut triangles, per mesh
  Marks seen, votes;   // per patch and side: flood membership; a seed's "inside on every cut" vote
  Marks tri_a, tri_b;  // per triangle: the first pair that cuts it (patch building)
  std::vector<uint32_t> parent, seeds, queue, radix;
  std::vector<uint32_t> near_of;  // per vertex: the other mesh's triangle whose cut made it a seed
  std::vector<uint32_t> kept_a, kept_b;  // vertices of A and of B that the pair's last contacts measured inside
  Marks keep;                            // per patch and side: the kept vertices, valued by their index in `crossing`
  std::vector<NearestCrossing> crossing;
  std::vector<glm::dvec3> remembered;    // the normals of the pair's last contacts
  std::vector<int> id_of;
  std::vector<std::vector<uint32_t>> patches;  // kept with their capacity; the first `num_patches` are in use
  std::vector<InsideVertex> in_b, in_a;
  std::vector<uint32_t> inside_ids_a, inside_ids_b;  // their welded indices, for convex_patch_axis
  std::vector<glm::dvec3> lens;
  std::vector<double> key;
  PairGeometry geometry;
};

// Ascending order of distinct 32-bit keys in three counting passes of 11 bits (8 KiB of
// counters on the stack): the order std::sort gives, in linear time (measured: sorting a large
// patch's seeds was 5% of nut_bolt's step).
void radix_sort(std::vector<uint32_t>& v, std::vector<uint32_t>& tmp) {
  tmp.resize(v.size());
  for (int shift : {0, 11, 22}) {
    uint32_t count[2049] = {0};
    for (uint32_t x : v) ++count[((x >> shift) & 0x7ff) + 1];
    for (int i = 0; i < 2048; ++i) count[i + 1] += count[i];
    for (uint32_t x : v) tmp[count[(x >> shift) & 0x7ff]++] = x;
    v.swap(tmp);
  }
}

void mark_cut_vertices(const MeshBvh& m, const std::vector<IntersectPair>& pairs, bool b_side, Marks& cut) {
  cut.clear(m.vertices.size());
  for (const auto& p : pairs)
    for (uint32_t x : m.triangles[b_side ? p.tb : p.ta]) cut.insert(m.weld[x]);
}

// Vertices (welded, with A-frame positions) of `m` inside the other mesh near this patch.
// `kept`: vertices of this side that the pair's last contacts measured inside (ContactMemory); a
// seed among them that the vote below finds outside gets the exact test (NearestCrossing) and
// stays inside where it still is.
void inside_vertices(const MeshBvh& m, bool b_side, const RelativePose& f, const MeshBvh& other,
                     const std::vector<IntersectPair>& pairs, const std::vector<uint32_t>& patch,
                     const Marks& cut, Scratch& sc, std::vector<InsideVertex>& out, const std::vector<uint32_t>& kept) {
  const std::vector<glm::dvec3>& normal_b = sc.geometry.normal_b;
  auto pos = [&](uint32_t v) { return b_side ? f.apply(m.vertices[v]) : m.vertices[v]; };
  // Votes of each seed: inside when on the inner side of every cut through its triangles. Exact
  // where the other surface is convex near the seed; where it is concave or a saddle a far cut's
  // plane can pass the other way, and the seed is lost although inside (a bowl nested in a bowl
  // missed a 0.9 mm deep vertex at about half of its steps, a ball on a torus ring loses its
  // deepest vertices). A seed the pair's last contacts measured (`kept`) gets the exact test
  // instead (NearestCrossing), so a resting contact keeps its vertices. Tried and dropped: the
  // exact test for every seed. It calmed the bowl stack tenfold (|qvel| at rest 0.1 -> 1e-2) but
  // made the ball on the torus ring rock at up to 0.2 rad/s (1e-3 then; 1e-2 -> 0.1 on a finer
  // torus), whatever the memory's thresholds: the ball's vertices now counted are the deepest
  // (vertical chords of 0.7 mm against 0.25), the ring's C-shaped patch has one normal tilted 29
  // degrees where the surface's is 56, and its deepest contact jumps between vertices 100 degrees
  // apart around the ring from step to step (measured again with the normals' hysteresis of
  // thinnest_direction: 1.6e-2 rad/s). Splitting curved patches by the cell of A's face normal
  // (a cube map), each with its own normal, left the helical nut patch without support (it slid
  // 2.8 mm down its bolt) and cap-1 ring clearing 50% too deep. Doing it needs a contact model for
  // curved patches first.
  Marks& votes = sc.votes;
  votes.clear(m.vertices.size());
  if (sc.near_of.size() < m.vertices.size()) sc.near_of.resize(m.vertices.size());  // written with each seed before read
  sc.seeds.clear();
  const glm::dmat3 rt = glm::transpose(f.rotation);
  Marks& keep = sc.keep;
  keep.clear(m.vertices.size());
  sc.crossing.assign(kept.size(), NearestCrossing{});
  for (uint32_t i = 0; i < kept.size(); ++i)
    if (kept[i] < m.vertices.size() && keep.insert(kept[i])) keep.value[kept[i]] = i;
  const double tie = 1e-18 * other.length_scale * other.length_scale;  // crossings this close are one point
  for (uint32_t pi : patch) {
    const IntersectPair& p = pairs[pi];
    // The cutting plane in this mesh's own frame (B's vertices then need no transform: one
    // rotation per pair, not one per vertex).
    const glm::dvec3 n_other = b_side ? rt * other.triangle_normals[p.ta] : normal_b[pi];
    const glm::dvec3 on_plane = b_side ? f.apply_inverse(p.p) : p.p;
    for (uint32_t x : m.triangles[b_side ? p.tb : p.ta]) {
      const uint32_t w = m.weld[x];
      const uint32_t in = glm::dot(n_other, m.vertices[w] - on_plane) < 0 ? 1 : 0;
      if (votes.insert(w)) votes.value[w] = in, sc.seeds.push_back(w), sc.near_of[w] = b_side ? p.ta : p.tb;
      else votes.value[w] &= in;
      if (keep.has(w)) {
        glm::dvec3 corners[3];
        const auto& t = other.triangles[b_side ? p.ta : p.tb];
        for (int k = 0; k < 3; ++k) corners[k] = b_side ? f.apply_inverse(other.vertices[t[k]]) : f.apply(other.vertices[t[k]]);
        sc.crossing[keep.value[w]].add(m.vertices[w], on_plane, b_side ? f.apply_inverse(p.q) : p.q, n_other, corners, tie);
      }
    }
  }
  for (uint32_t i = 0; i < kept.size(); ++i)
    if (kept[i] < m.vertices.size() && votes.has(kept[i]) && sc.crossing[i].inside == 1) votes.value[kept[i]] = 1;
  // The flood starts from the seeds voted inside, in vertex order, so ties resolve alike whatever
  // order the pairs came in. Only those are sorted: most seeds of a wide shallow patch are outside
  // (a nested bowl's 700 seeds hold 2 inside, and sorting all of them was a tenth of its query).
  std::vector<uint32_t>& queue = sc.queue;
  queue.clear();
  for (uint32_t w : sc.seeds)
    if (votes.value[w]) queue.push_back(w);
  if (queue.size() > 256) radix_sort(queue, sc.radix);
  else std::sort(queue.begin(), queue.end());
  Marks& seen = sc.seen;
  seen.clear(m.vertices.size());
  for (uint32_t w : queue) seen.insert(w), seen.value[w] = sc.near_of[w];
  for (size_t qi = 0; qi < queue.size() && queue.size() < kMaxFlood; ++qi) {
    const uint32_t v = queue[qi];
    for (uint32_t e = m.adj_begin[v]; e < m.adj_begin[v + 1]; ++e) {
      const uint32_t w = m.adj[e];
      if (seen.has(w) || cut.has(w)) continue;  // cut vertices: seeds decide
      seen.insert(w);
      seen.value[w] = seen.value[v];  // the cut triangle its flood came from
      queue.push_back(w);
    }
  }
  for (uint32_t v : queue) out.push_back({v, pos(v), seen.value[v]});
}

// Picks at most kRaysPerSide of the inside vertices: the deepest by the cheap estimate `key`
// (larger is deeper), then the farthest from those picked.
void pick(std::vector<InsideVertex>& in, const std::vector<double>& key, PickScratch& s) {
  if (in.size() <= kRaysPerSide) return;
  const uint32_t n = static_cast<uint32_t>(in.size());
  std::vector<uint32_t>& order = s.order;
  order.resize(n);
  std::iota(order.begin(), order.end(), 0u);
  // A strict total order (index breaks ties): selecting the deepest half and then sorting it
  // keeps exactly what a full sort would, in linear time (a partial sort's heap was 1% of nut_bolt).
  auto deeper = [&](uint32_t i, uint32_t j) { return key[i] > key[j] || (key[i] == key[j] && i < j); };
  constexpr size_t kDeepest = kRaysPerSide / 2;
  std::nth_element(order.begin(), order.begin() + kDeepest, order.end(), deeper);
  std::sort(order.begin(), order.begin() + kDeepest, deeper);
  s.kept.assign(order.begin(), order.begin() + kDeepest);
  std::vector<uint32_t>& kept = s.kept;
  // Positions as structure of arrays, and each one's squared distance to the kept set, updated
  // per kept point; then the farthest (the first of equals) joins (measured: these passes were
  // 12% of nut_bolt's step with pairs of glm vectors and the search inside the update).
  s.x.resize(n), s.y.resize(n), s.z.resize(n), s.d2.resize(n);
  double *x = s.x.data(), *y = s.y.data(), *z = s.z.data(), *d2 = s.d2.data();
  for (uint32_t i = 0; i < n; ++i) x[i] = in[i].pos.x, y[i] = in[i].pos.y, z[i] = in[i].pos.z;
  double kx[kDeepest], ky[kDeepest], kz[kDeepest];
  for (size_t c = 0; c < kDeepest; ++c) kx[c] = x[kept[c]], ky[c] = y[kept[c]], kz[c] = z[kept[c]];
  // The distance loops carry no index so that they vectorise; the farthest is found after each.
  auto farthest = [&] {
    uint32_t best = 0;
    for (uint32_t i = 1; i < n; ++i)
      if (d2[i] > d2[best]) best = i;
    return best;
  };
  for (uint32_t i = 0; i < n; ++i) d2[i] = INFINITY;
  for (size_t c = 0; c < kDeepest; ++c) {
    const double px = kx[c], py = ky[c], pz = kz[c];
    for (uint32_t i = 0; i < n; ++i) {
      const double dx = x[i] - px, dy = y[i] - py, dz = z[i] - pz;
      d2[i] = std::min(d2[i], dx * dx + dy * dy + dz * dz);
    }
  }
  uint32_t best = farthest();
  while (kept.size() < kRaysPerSide) {
    if (d2[best] == 0) break;
    kept.push_back(best);
    const double px = x[best], py = y[best], pz = z[best];
    for (uint32_t i = 0; i < n; ++i) {
      const double dx = x[i] - px, dy = y[i] - py, dz = z[i] - pz;
      d2[i] = std::min(d2[i], dx * dx + dy * dy + dz * dz);
    }
    best = farthest();
  }
  std::vector<InsideVertex>& out = s.out;
  out.clear();
  for (uint32_t k : kept) out.push_back(in[k]);
  in.swap(out);
}

// The mean normal of a patch with vertices inside: the direction in which moving B shrinks the
// overlap volume fastest, its gradient -(area vector of B's surface inside A) = +(A's inside B),
// from each side's inside vertices (MeshBvh::vertex_areas: a third of each triangle around
// them), both sides summed so that the two halves' discretisations average. Else `mean`, the
// curve-length mean of the cut faces' normals, which it replaces: along a long curved patch that
// mean weighs each stretch of the curve alike however deep the overlap there, so nothing in it
// restores a shape pushed off-centre. The nut on its bolt (one helical patch, 11k pairs) had its
// normal 0.5-0.7 degrees off the bolt's axis from the part-turn no full turn balanced, drifted
// 150-190 um sideways and tilted by 1 degree before it came to rest at about 4.3 s; by the
// volume's gradient, whose deeper side weighs more, it rests by 0.6 s, 14 um off the axis and
// tilted 0.04 degrees (with persistence's rule for such one-normal sets, contact_memory.cc;
// NutComesToRestCentredOnItsBolt). A gradient under a thousandth of the area it sums (a pin
// through a plate, its radial normals cancelling) has no direction: `mean` then.
// Its cost at rest: the gradient steps as vertices enter and leave. The resting nut's 10.6k
// crossing pairs differ by 2-6 grazing ones from query to query (so tracking, which needs the
// same set, seldom holds), the vertices at the curve's ends come and go with them, and the
// normal turns by up to 3 mrad each time (from (-0.8, -1.4)e-3 to (4.2, 1.9)e-3 off the axis,
// at the same four vertices). Each generated set jolts the nut a little, which keeps it moving at
// |w| ~1e-4 rad/s and past persistence's tolerance every 20-45 steps: 50 of 1000 resting steps
// generate (3.5 ms each), most of its resting step time. Tried and dropped (nut_bolt.xml from
// rest, 10 s):
// - The exact gradient from the intersection curve (B's surface inside A has the vector area
//   1/2 sum p x q over the curve's segments run along n_B x n_A; the nut's curve closes to
//   4e-17 m). Patch by patch it agreed with this gradient within 5 degrees at all 400 of the
//   collision bench's deep icosphere-torus patches, but was 30 degrees or more off at 27-30% of
//   the peg, cup and nut resting patches (where the vertex areas are coarse), and a region
//   bounded by several curves needs them all, which can fall in different patches (a ball sunk in
//   a torus hole: the band's two rims, each patch alone giving the normal upside down); with
//   patches grouped where their floods meet, the unit tests passed. Steady from query to query,
//   but 25 mrad off this one at the nut's resting pose: the nut screwed down its thread (yaw -1.8 degrees,
//   81 um off its axis by 10 s), rocking between two vertex sets at 1e-2 rad/s, and the ball in
//   the torus gained energy. With rays always cast from the vertices the last contacts measured
//   (pick()), the nut came to rest dead still (|qvel| 1.6e-8 from 4 s: nothing generated at rest),
//   but 133 um off its axis and tilted 0.47 degrees, and the ball on the torus ring rocked at
//   0.46 rad/s (those rays alone, with this gradient: the nut 88 um off, the ball at 0.055).
// - The seeds' areas weighted by their depth under their nearest cut plane, ramped over w of
//   the smaller size. At w = 3e-4 the nut came to rest (|qvel| 5e-6 at 10 s; 12 generating steps
//   in 1000 at rest, 53 against 177 us a step), but at 2e-4 it wandered 164 um off its axis and
//   at 4e-4 and 5e-4 it left its bolt: no margin either side.
// - A remembered normal kept as it is within 0.1 or 0.3 degrees of the choice (patch_normal.cc's
//   "the choice already" case): at 0.1 the nut moved as before (|qvel| 8e-5 at 10 s), at 0.3 it
//   wandered 180 um and tilted 0.8 degrees by 10 s (keeping any remembered normal within 5% of
//   the width, there too, 240 um).
glm::dvec3 overlap_gradient(const MeshBvh& a, const MeshBvh& b, const RelativePose& f, const std::vector<InsideVertex>& in_a,
                            const std::vector<InsideVertex>& in_b, const glm::dvec3& mean) {
  glm::dvec3 ga(0.0), gb(0.0);
  double area = 0;
  for (const auto& v : in_a) ga += a.vertex_areas[v.v], area += glm::length(a.vertex_areas[v.v]);
  for (const auto& v : in_b) gb += b.vertex_areas[v.v], area += glm::length(b.vertex_areas[v.v]);
  const glm::dvec3 g = ga - f.rotation * gb;
  const double len = glm::length(g);
  return len > 1e-3 * area && len > 0 ? g / len : mean;  // len > 0 guards the division (area 0: no inside vertex)
}

}  // namespace

void penetration_candidates(const MeshBvh& a, const MeshBvh& b, const RelativePose& f,
                            const std::vector<IntersectPair>& pairs, std::vector<ContactCandidate>& out,
                            const ContactMemory* memory) {
  const uint32_t np = static_cast<uint32_t>(pairs.size());
  if (np == 0) return;
  Scratch& sc = thread_scratch<Scratch>();  // per thread: queries run concurrently
  // The pair's last contacts (ContactMemory): their vertices stay inside where they still are
  // (inside_vertices), and their normals stay where they are still about as thin
  // (thinnest_direction). Both are hysteresis, so that a resting contact does not alternate
  // between two answers. Measured (1000 steps, |v| and |w| of the free bodies at 12 s, before /
  // with both): the bowl stack's upper bowl 1.6e-3 m/s, 3.4e-2 rad/s / 5.3e-5, 2.5e-3, its middle
  // one 2.7e-4, 4.1e-3 / 1.2e-6, 1.8e-5; the ball on the torus ring 8.6e-6, 4.9e-6 / 4.6e-7,
  // 1.3e-5 (at rest from 1 s on, where it rocked at 2-6e-2 rad/s until 2 s). Either alone fails:
  // the vertices alone left the ball rocking at 1e-2 rad/s (one patch normal flipping between two
  // face normals 25 degrees apart, step after step), the normals alone left the bowls rocking at
  // 5 s (1.9e-2 rad/s).
  // Tried and dropped: the exact test for every seed instead of the vote (bowls calm, but the ball
  // on the ring, its deepest vertices now counted, rocked at 1.6e-2 rad/s and its patch's normal
  // flipped as above); each contact's normal from the face its ray exits (the ball rocked at
  // 1e-2 rad/s: faceted normals).
  sc.kept_a.clear(), sc.kept_b.clear(), sc.remembered.clear();
  if (memory)
    for (int k = 0; k < std::min(memory->count, ContactMemory::kMax); ++k) {
      if (memory->vert_a[k] >= 0) sc.kept_a.push_back(static_cast<uint32_t>(memory->vert_a[k]));
      if (memory->vert_b[k] >= 0) sc.kept_b.push_back(static_cast<uint32_t>(memory->vert_b[k]));
      sc.remembered.push_back(memory->normal[k]);
    }
  // Patches: union pairs sharing a triangle of A or of B (each pair joins the first pair that
  // cut the same triangle; the partition does not depend on the order of the unions).
  std::vector<uint32_t>& parent = sc.parent;
  parent.resize(np);
  std::iota(parent.begin(), parent.end(), 0u);
  sc.tri_a.clear(a.triangles.size()), sc.tri_b.clear(b.triangles.size());
  for (uint32_t i = 0; i < np; ++i) {
    for (int side = 0; side < 2; ++side) {
      Marks& first = side == 0 ? sc.tri_a : sc.tri_b;
      const uint32_t t = side == 0 ? pairs[i].ta : pairs[i].tb;
      if (first.insert(t)) first.value[t] = i;
      else parent[find(parent, i)] = find(parent, first.value[t]);
    }
  }
  std::vector<std::vector<uint32_t>>& patches = sc.patches;
  size_t num_patches = 0;
  {
    std::vector<int>& id_of = sc.id_of;
    id_of.assign(np, -1);
    for (uint32_t i = 0; i < np; ++i) {
      const uint32_t r = find(parent, i);
      if (id_of[r] < 0) {
        id_of[r] = static_cast<int>(num_patches++);
        if (patches.size() < num_patches) patches.emplace_back();
        patches[id_of[r]].clear();
      }
      patches[id_of[r]].push_back(i);
    }
  }
  // Each pair's curve length and B's normal in A's frame, used by every step below.
  PairGeometry& geometry = sc.geometry;
  geometry.length.resize(np), geometry.normal_b.resize(np);
  for (uint32_t i = 0; i < np; ++i)
    geometry.length[i] = glm::length(pairs[i].q - pairs[i].p), geometry.normal_b[i] = f.rotation * b.triangle_normals[pairs[i].tb];
  mark_cut_vertices(a, pairs, false, sc.cut_a);
  mark_cut_vertices(b, pairs, true, sc.cut_b);
  const double scale = std::max(a.length_scale, b.length_scale);
  const glm::dmat3 rt = glm::transpose(f.rotation);
  std::vector<InsideVertex>&in_b = sc.in_b, &in_a = sc.in_a;
  std::vector<glm::dvec3>& lens = sc.lens;
  std::vector<double>& key = sc.key;

  for (size_t pid = 0; pid < num_patches; ++pid) {
    const auto& patch = patches[pid];
    glm::dvec3 sum(0.0), sum_a(0.0), lo(INFINITY), hi(-INFINITY);
    for (uint32_t pi : patch) {
      const IntersectPair& p = pairs[pi];
      const double w = geometry.length[pi] + 1e-9 * scale;  // a touching point still votes
      const glm::dvec3 &na = a.triangle_normals[p.ta], &nb = geometry.normal_b[pi];
      sum += (na - nb) * w, sum_a += na * w;
      lo = glm::min(lo, glm::min(p.p, p.q)), hi = glm::max(hi, glm::max(p.p, p.q));
    }
    glm::dvec3 n = glm::length(sum) > 1e-9 * glm::length(sum_a) ? sum : sum_a;
    if (!(glm::length(n) > 0)) n = glm::dvec3(0, 0, 1);  // every cut triangle degenerate: any unit vector
    n = glm::normalize(n);  // |n| > 0 checked above
    in_b.clear(), in_a.clear();
    inside_vertices(b, true, f, a, pairs, patch, sc.cut_b, sc, in_b, sc.kept_b);
    inside_vertices(a, false, f, b, pairs, patch, sc.cut_a, sc, in_a, sc.kept_a);
    n = overlap_gradient(a, b, f, in_a, in_b, n);
    // The lens of this patch (its crossing points, then B's and A's inside vertices), evenly
    // subsampled to about kMaxLensPoints; its thinnest face-normal direction replaces the mean
    // normal. Only the subsample is written (nut_bolt's patch has 26k lens points: copying them
    // all before subsampling was 1.6% of its step).
    lens.clear();
    {
      const size_t total = 2 * patch.size() + in_b.size() + in_a.size();
      const size_t stride = std::max<size_t>(1, total / kMaxLensPoints);
      for (size_t i = 0; i < total; i += stride) {
        if (i < 2 * patch.size()) lens.push_back(i % 2 == 0 ? pairs[patch[i / 2]].p : pairs[patch[i / 2]].q);
        else if (i < 2 * patch.size() + in_b.size()) lens.push_back(in_b[i - 2 * patch.size()].pos);
        else lens.push_back(in_a[i - 2 * patch.size() - in_b.size()].pos);
      }
    }
    double thickness = 0.0;
    n = thinnest_direction(a, pairs, geometry, patch, lens, n, &thickness, sc.remembered);
    ConvexPatchAxis axis;
    // Where both sides are convex the lens's width along n is at most the overlap along n, so an axis
    // overlapping less than that width is better; a tight one (its overlap is the real one, not the
    // pieces' hulls': convex_patch.cc) competes with the overlap along n itself.
    std::vector<uint32_t>&inside_a = sc.inside_ids_a, &inside_b = sc.inside_ids_b;
    inside_a.clear(), inside_b.clear();
    if (in_a.size() <= kMaxInsideForAxis && in_b.size() <= kMaxInsideForAxis) {  // more would not fit its face limit
      for (const auto& v : in_a) inside_a.push_back(v.v);
      for (const auto& v : in_b) inside_b.push_back(v.v);
    }
    const PatchFeatures features{&pairs, &patch, &inside_a, &inside_b};
    const bool found = convex_patch_axis(a, b, f, features, n, &axis);
    const double margin = axis.edge_edge ? kEdgeAxisMargin : kAxisMargin;
    const bool by_axis = found &&
                         (axis.overlap < (1 - margin) * thickness ||
                          (axis.overlap < (1 - margin) * axis.current_overlap && convex_patch_tight(a, b, f, features, axis)));
    if (by_axis) n = axis.normal, thickness = axis.overlap;
    double cmin = INFINITY, cmax = -INFINITY;
    for (uint32_t pi : patch)
      for (const glm::dvec3& c : {pairs[pi].p, pairs[pi].q}) cmin = std::min(cmin, glm::dot(n, c)), cmax = std::max(cmax, glm::dot(n, c));
    const double reach = 2 * glm::length(hi - lo) + 1e-6 * scale;  // rays longer than the patch's size would leave it

    size_t produced = 0;
    key.clear();
    for (const auto& v : in_b) key.push_back(cmax - glm::dot(n, v.pos));
    pick(in_b, key, sc.picking);
    key.clear();
    for (const auto& v : in_a) key.push_back(glm::dot(n, v.pos) - cmin);
    pick(in_a, key, sc.picking);
    const glm::dvec3 exit_b = rt * -n;
    for (const auto& v : in_b) {  // B's vertex inside A: exit A along +n
      int32_t hit = -1;
      const double t = ray_cast(a, v.pos, n, reach + std::max(0.0, cmax - glm::dot(n, v.pos)), &hit, static_cast<int32_t>(v.near));
      if (t < 0) continue;
      ContactCandidate c;
      c.contact.pos = v.pos + n * (0.5 * t);
      c.contact.normal = n;
      c.contact.dist = -t;
      c.contact.tri_a = hit;
      c.contact.vert_b = static_cast<int32_t>(v.v);
      c.patch = static_cast<int>(pid);
      out.push_back(c), ++produced;
    }
    for (const auto& v : in_a) {  // A's vertex inside B: exit B along -n, cast in B's frame
      int32_t hit = -1;
      const double t = ray_cast(b, f.apply_inverse(v.pos), exit_b, reach + std::max(0.0, glm::dot(n, v.pos) - cmin), &hit,
                                static_cast<int32_t>(v.near));
      if (t < 0) continue;
      ContactCandidate c;
      c.contact.pos = v.pos - n * (0.5 * t);
      c.contact.normal = n;
      c.contact.dist = -t;
      c.contact.tri_b = hit;
      c.contact.vert_a = static_cast<int32_t>(v.v);
      c.patch = static_cast<int>(pid);
      out.push_back(c), ++produced;
    }
    if (produced == 0) {
      // Midway through the lens along n: the crossing points lie on its two ends. (With inside
      // vertices whose rays all missed, an open mesh, the picked ones stand for all of them.)
      double lo = cmin, hi = cmax;
      for (const auto* side : {&in_b, &in_a})
        for (const auto& v : *side) lo = std::min(lo, glm::dot(n, v.pos)), hi = std::max(hi, glm::dot(n, v.pos));
      for (uint32_t pi : patch) {
        ContactCandidate c;
        const glm::dvec3 mid = (pairs[pi].p + pairs[pi].q) * 0.5;
        c.contact.pos = mid + n * (0.5 * (lo + hi) - glm::dot(n, mid));
        c.contact.normal = n;
        c.contact.dist = -thickness;  // no vertex inside: the lens's thickness along n is the depth
        c.contact.tri_a = static_cast<int32_t>(pairs[pi].ta);
        c.contact.tri_b = static_cast<int32_t>(pairs[pi].tb);
        c.patch = static_cast<int>(pid);
        out.push_back(c);
      }
    }
    if (by_axis && axis.edge_edge) {  // the deepest point of an edge-edge crossing, which no vertex measures
      ContactCandidate c;
      c.contact.pos = axis.point;
      c.contact.normal = n;
      c.contact.dist = -axis.overlap;
      c.contact.tri_a = axis.tri_a, c.contact.tri_b = axis.tri_b;
      c.patch = static_cast<int>(pid);
      out.push_back(c);
    }
  }
}

}  // namespace kcbp::detail
