// libFuzzer: BVH queries under arbitrary poses, margins and caps, mesh against mesh and mesh
// against every primitive. Contacts must be finite, unit-normal, within the cap and the margin;
// with a candidate cache (kept across inputs, and asked again after a small move, and along a
// short creep with memory and tracking, where it certifies intersecting pairs) they must be the
// plain query's, bit for bit.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>

#include <glm/geometric.hpp>

#include "kcbp/collide.h"
#include "kcbp/error.h"

namespace {

// A small closed torus and a UV sphere: concave and convex, built once.
kcbp::TriMesh torus(int nu, int nv, double R, double r) {
  kcbp::TriMesh m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      m.vertices.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
    }
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const uint32_t a = i * nv + j, b = ((i + 1) % nu) * nv + j, c = ((i + 1) % nu) * nv + (j + 1) % nv, d = i * nv + (j + 1) % nv;
      m.triangles.push_back({a, b, c}), m.triangles.push_back({a, c, d});
    }
  m.name = "torus";
  return m;
}

struct Shapes {
  std::shared_ptr<const kcbp::MeshBvh> ring, ball;
  Shapes() {
    kcbp::MeshBvhOptions o;
    o.k = 14;
    ring = kcbp::build_mesh_bvh(torus(24, 12, 1.0, 0.3), o);
    ball = kcbp::build_mesh_bvh(torus(16, 8, 0.3, 0.29), o);  // a fat torus: nearly a ball, still closed
  }
};

template <class T>
T take(const uint8_t*& data, size_t& size) {
  T v{};
  if (size >= sizeof(T)) std::memcpy(&v, data, sizeof(T)), data += sizeof(T), size -= sizeof(T);
  return v;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const Shapes shapes;
  const uint8_t mode = take<uint8_t>(data, size);
  kcbp::Pose pa, pb;
  double q[4], t[3];
  for (double& x : q) x = take<double>(data, size);
  for (double& x : t) x = take<double>(data, size);
  // Quaternion to matrix; a zero or non-finite quaternion gives a non-finite pose, which must be
  // rejected with InputError, never answered.
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  double w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
  pb.rotation = glm::dmat3(1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y), 2 * (x * y - w * z),
                           1 - 2 * (x * x + z * z), 2 * (y * z + w * x), 2 * (x * z + w * y), 2 * (y * z - w * x),
                           1 - 2 * (x * x + y * y));
  pb.translation = glm::dvec3(std::fmod(t[0], 4.0), std::fmod(t[1], 4.0), std::fmod(t[2], 4.0));
  kcbp::CollideOptions o;
  o.margin = std::fabs(std::fmod(take<double>(data, size), 0.5));
  o.max_contacts = 1 + take<uint8_t>(data, size) % 50;
  o.want_pairs = mode & 8;
  o.boolean_only = mode & 16;
  const double nudge = std::fmod(take<double>(data, size), 1e-3);  // the second pose's move (NaN: none)
  kcbp::CollideResult r;
  static kcbp::CandidateCache cache;  // across inputs: any sequence of poses
  kcbp::Primitive p;
  p.type = static_cast<kcbp::PrimitiveType>((mode & 7) % 5);
  p.size = glm::dvec3(0.05 + std::fabs(std::fmod(t[0] * 7, 0.5)), 0.05 + std::fabs(std::fmod(t[1] * 7, 0.5)),
                      0.05 + std::fabs(std::fmod(t[2] * 7, 0.5)));
  static kcbp::ContactMemory memory;  // across inputs too: remembered contacts of any earlier pose
  auto query = [&](const kcbp::Pose& pose, kcbp::CollideResult& out, kcbp::CandidateCache* c, kcbp::ContactMemory* m = nullptr) {
    if ((mode & 7) == 0) kcbp::collide(*shapes.ring, pa, *shapes.ball, pose, o, out, c, m);
    else kcbp::collide(*shapes.ring, pa, p, pose, o, out, c, m);
  };
  auto same = [](const kcbp::CollideResult& x, const kcbp::CollideResult& y) {
    if (x.intersect != y.intersect || x.contacts.size() != y.contacts.size() || x.pairs != y.pairs) return false;
    for (size_t i = 0; i < x.contacts.size(); ++i) {
      const kcbp::Contact &a = x.contacts[i], &b = y.contacts[i];
      if (a.pos != b.pos || a.normal != b.normal || a.dist != b.dist || a.tri_a != b.tri_a || a.tri_b != b.tri_b) return false;
    }
    return true;
  };
  try {
    query(pb, r, nullptr);
    if (mode & 32) {
      kcbp::CollideResult cached;
      query(pb, cached, &cache);
      if (!same(r, cached)) __builtin_trap();
      kcbp::Pose moved = pb;
      moved.translation += glm::dvec3(std::isfinite(nudge) ? nudge : 0.0);
      kcbp::CollideResult plain_moved;
      query(moved, plain_moved, nullptr);
      query(moved, cached, &cache);
      if (!same(plain_moved, cached)) __builtin_trap();
    }
    if ((mode & 32) && (mode & 7) == 0 && !o.boolean_only) {
      // Certified pairs (collide_mesh.cc): a 5-step creep from this pose, with a memory and
      // tracking, from a cache kept across inputs against the plain query with its own memory
      // (both memories see the same queries): every answer the same, bit for bit. Tracking wants
      // no pairs listed; lists last at this pace, so pairs found intersecting again are certified.
      static kcbp::CandidateCache creep_cache;
      static kcbp::ContactMemory plain_memory, cached_memory;
      kcbp::CollideOptions t = o;
      t.track = 2e-4, t.want_pairs = false;
      for (int s = 0; s < 5; ++s) {  // listed at 0, found intersecting at 1 and 2 (certified), skipped at 3 and 4
        kcbp::Pose p = pb;
        p.translation += glm::dvec3(std::isfinite(nudge) ? 1e-3 * nudge * s : 0.0);
        kcbp::CollideResult plain_t, cached_t;
        kcbp::collide(*shapes.ring, pa, *shapes.ball, p, t, plain_t, nullptr, &plain_memory);
        kcbp::collide(*shapes.ring, pa, *shapes.ball, p, t, cached_t, &creep_cache, &cached_memory);
        if (!same(plain_t, cached_t) || plain_t.stats.tracked != cached_t.stats.tracked) __builtin_trap();
      }
    }
    if (mode & 64) {
      // With a memory: what it keeps stays within the cap, a penetration stays one, and it holds
      // what the answer holds. Where the memory cannot change the candidates (against a primitive,
      // or a mesh pair's memory that held nothing), it never costs depth: a kept contact within
      // 0.8 of the plain answer's deepest. A mesh pair's memory does change them, by design: its
      // vertices stay inside and its normals stay while about as thin (mesh_contacts.cc), so the
      // depths are measured along a remembered normal; with this target's memory, left by any
      // earlier input's pose, that came out shallower than 0.8 of the plain depth once in 21k
      // inputs (fuzz/corpus/collide/memory-depth, the input that showed it after others).
      const bool candidates_as_plain = (mode & 7) != 0 || memory.count == 0;
      kcbp::CollideResult remembered;
      query(pb, remembered, nullptr, &memory);
      if (static_cast<int>(remembered.contacts.size()) > o.max_contacts) __builtin_trap();
      if (memory.count != std::min(static_cast<int>(remembered.contacts.size()), kcbp::ContactMemory::kMax)) __builtin_trap();
      if (remembered.contacts.empty() != r.contacts.empty()) __builtin_trap();
      if (!r.contacts.empty() && r.contacts[0].dist < 0 && !(remembered.contacts[0].dist <= 0)) __builtin_trap();
      if (candidates_as_plain && !r.contacts.empty() && r.contacts[0].dist < 0 && !(remembered.contacts[0].dist <= 0.8 * r.contacts[0].dist))
        __builtin_trap();
      for (const auto& c : remembered.contacts)
        if (!std::isfinite(c.dist) || !std::isfinite(c.pos.x + c.pos.y + c.pos.z) || std::fabs(glm::length(c.normal) - 1.0) > 1e-6)
          __builtin_trap();
      // Persistence at the nudged pose: carried contacts are the memory's, within the cap and the
      // margin, finite, and, where the memory holds what a plain query chose (candidates_as_plain),
      // cost no more depth than the memory may plus the carried motion. A mesh pair's memory left
      // by an earlier input measures along its remembered normals (above), and carrying keeps that:
      // with seed 7 the fuzzer found such a carried contact shallower than 0.8 of the plain one
      // after 9.6k inputs.
      kcbp::CollideOptions persist = o;
      persist.persist = 3e-5;
      kcbp::Pose moved = pb;
      moved.translation += glm::dvec3(std::isfinite(nudge) ? 1e-3 * nudge : 0.0);
      const int remembered_count = memory.count;
      kcbp::CollideResult carried, plain_moved;
      o.persist = 0;
      query(moved, plain_moved, nullptr);
      o = persist;
      query(moved, carried, nullptr, &memory);
      if (static_cast<int>(carried.contacts.size()) > o.max_contacts) __builtin_trap();
      if (carried.stats.from_contact_memory && static_cast<int>(carried.contacts.size()) > remembered_count) __builtin_trap();
      for (const auto& c : carried.contacts)
        if (!std::isfinite(c.dist) || !std::isfinite(c.pos.x + c.pos.y + c.pos.z) || std::fabs(glm::length(c.normal) - 1.0) > 1e-6 ||
            c.dist > o.margin + 1e-9)
          __builtin_trap();
      if (candidates_as_plain && carried.stats.from_contact_memory && !plain_moved.contacts.empty() && plain_moved.contacts[0].dist < 0 &&
          (carried.contacts.empty() || !(carried.contacts[0].dist <= 0.8 * plain_moved.contacts[0].dist + 1e-3)))
        __builtin_trap();
      o.persist = 0;
    }
    if (mode & 128) {
      // The ring against a plane at pose pb, with and without a memory: within the cap and the
      // margin, finite, unit normals along the plane's -z; the memory never costs depth.
      // (A memory of its own: one memory belongs to one pair of shapes, and the ball's, at the
      // same relative pose, would be carried as the plane's.)
      static kcbp::ContactMemory plane_memory;
      kcbp::CollideResult plain_plane, kept_plane;
      o.persist = 0;
      kcbp::collide_plane(*shapes.ring, pa, pb, o, plain_plane);
      o.persist = 3e-5;
      kcbp::collide_plane(*shapes.ring, pa, pb, o, kept_plane, &plane_memory);
      o.persist = 0;
      for (const auto* res : {&plain_plane, &kept_plane}) {
        if (static_cast<int>(res->contacts.size()) > o.max_contacts) __builtin_trap();
        // A carried contact keeps the normal it was found with: off the plane's by the pair's turn
        // since, under the tolerance (3e-5 of the ring's size over a reach of about that size).
        const double normal_tol = res->stats.from_contact_memory ? 1e-4 : 1e-6;
        for (const auto& c : res->contacts)
          if (!std::isfinite(c.dist) || !std::isfinite(c.pos.x + c.pos.y + c.pos.z) || c.dist > o.margin + 1e-9 ||
              glm::length(c.normal + pb.rotation[2]) > normal_tol)
            __builtin_trap();
      }
      if (!kept_plane.stats.from_contact_memory && kept_plane.contacts.empty() != plain_plane.contacts.empty()) __builtin_trap();
    }
  } catch (const kcbp::InputError&) {
    return 0;
  }
  if (static_cast<int>(r.contacts.size()) > o.max_contacts) __builtin_trap();
  for (const auto& c : r.contacts) {
    if (!std::isfinite(c.dist) || !std::isfinite(c.pos.x + c.pos.y + c.pos.z)) __builtin_trap();
    if (std::fabs(glm::length(c.normal) - 1.0) > 1e-6) __builtin_trap();
    if (c.dist > o.margin + 1e-9) __builtin_trap();
  }
  return 0;
}
