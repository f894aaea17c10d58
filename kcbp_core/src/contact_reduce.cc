#include <algorithm>
#include <cmath>
#include <numeric>

#include <glm/geometric.hpp>

#include "kcbp/contacts.h"

namespace kcbp {

void reduce_contacts(const std::vector<ContactCandidate>& cands, int max_contacts, double spacing,
                     std::vector<Contact>& out) {
  out.clear();
  if (cands.empty() || max_contacts < 1) return;
  // Deepest first; ties by position so the choice does not depend on traversal order.
  std::vector<uint32_t> order(cands.size());
  std::iota(order.begin(), order.end(), 0u);
  auto deeper = [&](uint32_t i, uint32_t j) {
    const Contact &a = cands[i].contact, &b = cands[j].contact;
    if (a.dist != b.dist) return a.dist < b.dist;
    if (a.pos.x != b.pos.x) return a.pos.x < b.pos.x;
    if (a.pos.y != b.pos.y) return a.pos.y < b.pos.y;
    return a.pos.z < b.pos.z;
  };
  std::sort(order.begin(), order.end(), deeper);
  std::vector<uint32_t> kept;
  std::vector<char> used(cands.size(), 0);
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
    kept.push_back(pick), used[pick] = 1;
  }
  // 2. Spread: the candidate farthest from everything kept (ties to the deeper one, which comes
  //    first in `order`), until the cap or until only near-duplicates remain.
  std::vector<double> min_d2(cands.size(), INFINITY);
  auto update = [&](uint32_t k) {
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
    kept.push_back(pick), used[pick] = 1;
    update(pick);
  }
  std::sort(kept.begin(), kept.end(), deeper);
  for (uint32_t i : kept) out.push_back(cands[i].contact);
}

}  // namespace kcbp
