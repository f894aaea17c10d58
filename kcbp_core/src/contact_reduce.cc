#include <algorithm>
#include <cmath>
#include <numeric>

#include <glm/geometric.hpp>

#include "collide_internal.h"
#include "kcbp/contacts.h"
#include "kcbp/gjk.h"
#include "thread_scratch.h"

namespace kcbp {
namespace {

// One contact for all of them, where MuJoCo takes one per pair (a sphere or an ellipsoid against a
// mesh; every pair with multiccd off). The deepest candidate alone pushes along its own normal
// at its own point: a ball cradled by a ring (a torus hole) or a groove is pushed sideways by
// whichever side is deepest, jumps from side to side each step and sinks (a sphere in the
// ball_torus scene rested 6.6 mm below the geometric answer, rocking at up to 0.3 rad/s). Instead:
//   groups  candidates sharing a patch and a normal (a mesh pair's patch; one triangle of a
//           primitive pair) act as one: their deepest depth, at their centre of pressure (the
//           depth-weighted mean position, so a whole ring pushing up acts on its axis);
//   normal  the smallest translation along a single direction that clears every group,
//   dist    linearised: t n clears group g (depth d_g, normal n_g) when t (n . n_g) >= d_g, and the
//           smallest such t over unit n is 1 / |w| at the point w of the convex hull of the
//           vectors n_g / d_g nearest the origin (GJK finds it, and the few groups spanning it);
//   pos     w's barycentric mix of the spanning groups' positions: for a sphere, on the line
//           through its centre along n where those groups are equally deep (a ball centred on
//           a ring), so the contact adds no torque there.
// Where the deepest group's own translation clears the others (a convex contact) the answer is
// that group: the deepest candidate, as before, at its group's centre of pressure (a primitive's
// triangle: the candidate itself; a box face on a mesh face: the face's middle, not a corner).
// Returns false where no single direction clears them (pressed from opposite sides) or it would
// take over 4 times the deepest depth: the caller keeps the deepest.
struct ClearingScratch {
  std::vector<glm::dvec3> v;     // the penetrating candidates' clearing vectors
  std::vector<uint32_t> member;  // the candidate behind each
};

// A group's centre of pressure: its members' depth-weighted mean position.
glm::dvec3 group_centre(const std::vector<ContactCandidate>& cands, const ContactCandidate& of) {
  double weight = 0;
  glm::dvec3 pos(0.0);
  for (const ContactCandidate& c : cands)
    if (c.contact.dist < 0 && c.patch == of.patch && c.contact.normal == of.contact.normal)
      weight -= c.contact.dist, pos -= c.contact.pos * c.contact.dist;
  return pos / weight;  // weight >= -of.contact.dist > 0
}

bool clearing_contact(const std::vector<ContactCandidate>& cands, uint32_t deepest, double tolerance, Contact& out) {
  const Contact& d0 = cands[deepest].contact;
  if (!(d0.dist < 0)) return false;  // nothing penetrates: the nearest is the answer
  // First the common case in one pass, with no allocation: the deepest candidate's translation
  // clears every other candidate, hence every group (a group is as deep as its deepest member).
  {
    bool cleared = true;
    double weight = 0;
    glm::dvec3 pos(0.0);
    for (const ContactCandidate& c : cands) {
      if (!(c.contact.dist < 0)) continue;
      const double d = -c.contact.dist;
      cleared = cleared && d <= -d0.dist * glm::dot(c.contact.normal, d0.normal) + tolerance;
      if (c.patch == cands[deepest].patch && c.contact.normal == d0.normal) weight += d, pos += c.contact.pos * d;
    }
    if (cleared) {
      out = d0;
      out.pos = pos / weight;  // weight >= -d0.dist > 0
      return true;
    }
  }
  // GJK runs over every penetrating candidate's vector, not over the groups' vectors: a group's
  // shallower members lie on its deepest member's ray beyond it, so they leave the nearest point
  // of the hull (and its distance) unchanged, and the support never picks them over the deepest.
  // Only the few spanning candidates then need their group's centre. (Forming every group first,
  // by sorting the candidates on patch and normal, was 43% of this function for a ball resting in
  // a bowl, which takes this path at every step.) Scratch per thread.
  ClearingScratch& scratch = detail::thread_scratch<ClearingScratch>();
  std::vector<glm::dvec3>& v = scratch.v;
  std::vector<uint32_t>& member = scratch.member;
  v.clear(), member.clear();
  for (uint32_t i = 0; i < cands.size(); ++i)
    if (cands[i].contact.dist < 0) v.push_back(cands[i].contact.normal / -cands[i].contact.dist), member.push_back(i);
  const double depth0 = -d0.dist;  // the deepest group's depth: `deepest` is the deepest candidate
  GjkInput in;
  in.initial_direction = d0.normal / depth0;
  in.separation = INFINITY;  // the distance itself, not a bound
  in.tolerance = 1e-12 / depth0;
  const GjkOutput g = gjk(PointSetSupport<glm::dvec3>{v.data(), static_cast<uint32_t>(v.size())}, OriginSupport{}, in);
  const double w = g.distance;
  if (g.status != GjkStatus::kNear || g.simplex_size < 1 || !(w * 4 * depth0 > 1)) return false;
  out = d0;
  out.normal = g.point_a / w;
  out.dist = -1 / w;
  out.pos = glm::dvec3(0.0);
  for (int k = 0; k < g.simplex_size; ++k)
    out.pos += group_centre(cands, cands[member[g.simplex_index_a[k]]]) * g.simplex_lambda[k];
  return true;
}

}  // namespace

namespace detail {

bool near_any(const std::vector<ContactCandidate>& cands, const std::vector<uint32_t>& kept, uint32_t i, double spacing) {
  for (uint32_t k : kept)
    if (glm::length(cands[k].contact.pos - cands[i].contact.pos) <= spacing) return true;
  return false;
}

std::vector<uint32_t> deepest_first(const std::vector<ContactCandidate>& cands) {
  std::vector<uint32_t> order(cands.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](uint32_t i, uint32_t j) { return deeper_contact(cands[i].contact, cands[j].contact); });
  return order;
}

void spread_contacts(const std::vector<ContactCandidate>& cands, const std::vector<uint32_t>& order, int max_contacts,
                     double spacing, std::vector<uint32_t>& kept) {
  std::vector<char> used(cands.size(), 0);
  std::vector<double> min_d2(cands.size(), INFINITY);
  auto update = [&](uint32_t k) {
    used[k] = 1;
    for (uint32_t i = 0; i < cands.size(); ++i) {
      const glm::dvec3 d = cands[i].contact.pos - cands[k].contact.pos;
      min_d2[i] = std::min(min_d2[i], glm::dot(d, d));
    }
  };
  for (uint32_t k : kept) update(k);
  const double spacing2 = spacing * spacing;
  while (static_cast<int>(kept.size()) < max_contacts) {
    double best = spacing2;
    int pick = -1;
    for (uint32_t i : order)
      if (!used[i] && min_d2[i] > best) best = min_d2[i], pick = static_cast<int>(i);
    if (pick < 0) break;
    kept.push_back(pick);
    update(pick);
  }
}

}  // namespace detail

void reduce_contacts(const std::vector<ContactCandidate>& cands, int max_contacts, double spacing,
                     std::vector<Contact>& out) {
  out.clear();
  if (cands.empty() || max_contacts < 1) return;
  if (max_contacts == 1) {  // the deepest alone, in one pass: no sort
    uint32_t deepest = 0;
    for (uint32_t i = 1; i < cands.size(); ++i)
      if (deeper_contact(cands[i].contact, cands[deepest].contact)) deepest = i;
    Contact c;
    if (clearing_contact(cands, deepest, spacing, c)) {
      out.push_back(c);
      return;
    }
  }
  const std::vector<uint32_t> order = detail::deepest_first(cands);
  std::vector<uint32_t> kept;
  // 1. The deepest of each patch, deepest patches first. Depths within `tie` of the deepest count
  //    as equal (a flat face resting on a flat face): among those the one farthest from the
  //    patch's centroid, so the spread step that follows starts from an extreme point and a
  //    capped set spans the face instead of starting from its middle.
  const double tie = spacing;  // flat-on-flat depths differ by rounding only; curved ones by more
  std::vector<int> patches_seen;
  for (uint32_t i : order) {
    if (static_cast<int>(kept.size()) >= max_contacts) break;
    const int p = cands[i].patch;
    if (std::find(patches_seen.begin(), patches_seen.end(), p) != patches_seen.end()) continue;
    patches_seen.push_back(p);
    glm::dvec3 centroid(0.0);
    int n = 0;
    for (const auto& c : cands)
      if (c.patch == p) centroid += c.contact.pos, ++n;
    centroid /= static_cast<double>(n);  // n >= 1: candidate i is in patch p
    uint32_t pick = i;
    double far = -1;
    for (uint32_t j : order) {
      if (cands[j].patch != p) continue;
      if (cands[j].contact.dist > cands[i].contact.dist + tie) break;  // `order` is by depth
      const glm::dvec3 d = cands[j].contact.pos - centroid;
      if (glm::dot(d, d) > far) far = glm::dot(d, d), pick = j;
    }
    // Two patches can share their deepest point: the two intersection curves that bound one
    // band-shaped overlap (a ball seated on a ring) are two patches over the same inside
    // vertices. The point is kept once (twice, it was two contacts in one place: a doubled
    // stiffness there and a wasted slot of the cap).
    if (detail::near_any(cands, kept, pick, spacing)) continue;
    kept.push_back(pick);
  }
  // 2. Spread: the candidate farthest from everything kept (ties to the deeper one, which comes
  //    first in `order`), until the cap or until only near-duplicates remain.
  detail::spread_contacts(cands, order, max_contacts, spacing, kept);
  std::sort(kept.begin(), kept.end(), [&](uint32_t i, uint32_t j) { return deeper_contact(cands[i].contact, cands[j].contact); });
  for (uint32_t i : kept) out.push_back(cands[i].contact);
}

}  // namespace kcbp
