// Contact candidates and their reduction to MuJoCo's cap (after Bullet's and Jolt's manifold
// reduction): keep the deepest contact of every patch, then add the candidate farthest from
// those kept until the cap is reached, so that the kept set spans the contact area. With a cap of
// one, the contact that clears the whole set along one direction instead (contact_reduce.cc).
#pragma once
#include <vector>

#include <glm/vec3.hpp>

#include "kcbp/collide.h"

namespace kcbp {

struct ContactCandidate {
  Contact contact;  // frame chosen by the caller (the same for every candidate)
  int patch = 0;    // candidates of one connected contact region share a patch id
};

// Deepest first; ties by position, so that an order does not depend on the order candidates came in.
inline bool deeper_contact(const Contact& a, const Contact& b) {
  if (a.dist != b.dist) return a.dist < b.dist;
  if (a.pos.x != b.pos.x) return a.pos.x < b.pos.x;
  if (a.pos.y != b.pos.y) return a.pos.y < b.pos.y;
  return a.pos.z < b.pos.z;
}

// Writes at most max_contacts (>= 1) contacts into out_contacts, deepest first. `spacing` is the
// distance under which two candidates count as the same point (a multiple of the length scale).
void reduce_contacts(const std::vector<ContactCandidate>& candidates, int max_contacts, double spacing,
                     std::vector<Contact>& out_contacts);

}  // namespace kcbp
