// Temporal coherence for mesh pairs, exact by construction: two certificates per pair, each of
// which lets a query skip work that provably finds nothing.
//
// Apart: a mesh-mesh query that finds no contact also proves a lower bound on the two meshes'
// distance (CollideResult::separation). While B's points have since moved less than
// separation - margin relative to A, the same query would find no contact again, so the pair is
// answered without it.
// Near or in contact: the core's CandidateCache (kcbp/collide.h), the triangle pairs (or, against
// a primitive, the leaves) a query reached with enlarged cull distances; while the motion stays
// within that skin the query runs those candidates alone and returns what the full query would,
// bit for bit.
//
// Either way a cached answer is exactly the query's, whatever the cache holds: results stay
// bit-identical with the thread pool on or off and through mj_copyData and mj_resetData, and the
// cache needs no per-mjData state. It lives per thread (no locking); a thread that meets the pair
// with another mjData's poses only re-proves more often.
//
// An entry is valid for the very meshes it was proven on: it holds weak references to their
// BVHs and compares control blocks, which stay allocated while the entry refers to them, so a
// new model whose BVH reuses a freed one's address can never match a stale entry.
#pragma once
#include <cmath>
#include <algorithm>
#include <cstdint>
#include <iterator>
#include <memory>
#include <unordered_map>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <glm/vec3.hpp>

#include "kcbp/bvh.h"
#include "kcbp/collide.h"

namespace kcbp::plugin {

class CoherenceCache {
 public:
  // The relative pose of B in A's frame (x_A = rotation * x_B + translation).
  struct Relative {
    glm::dmat3 rotation{1.0};
    glm::dvec3 translation{0.0};
  };
  static Relative RelativeOf(const Pose& a, const Pose& b) {
    const glm::dmat3 at = glm::transpose(a.rotation);
    return {at * b.rotation, at * (b.translation - a.translation)};
  }

  // What the cache holds for one pair.
  struct Entry {
    std::weak_ptr<const MeshBvh> a, b;
    bool has_b = false;  // b is a mesh (not a primitive, whose b stays empty)
    bool apart = false;  // the separation certificate below holds
    Relative pose;
    double separation = 0;
    double reach_b = 0;  // bounds |x| over B's points (its root sphere about B's origin)
    CandidateCache candidates;
  };

  // The pair's entry (one lookup per query), emptied when it held other meshes; b null for a
  // primitive.
  Entry& For(uint64_t key, const std::shared_ptr<const MeshBvh>& a, const std::shared_ptr<const MeshBvh>& b) {
    auto it = entries_.find(key);
    if (it != entries_.end() && Same(it->second.a, a) && Same(it->second.b, b)) return it->second;
    if (it == entries_.end()) {
      if (entries_.size() >= sweep_at_) Sweep();
      if (entries_.size() >= kMaxEntries) entries_.clear();  // that many live pairs on one thread: start over
    }
    Entry& e = entries_[key];
    e = Entry{};
    e.a = a, e.b = b, e.has_b = b != nullptr;
    return e;
  }

  // True when the pair was proven apart by more than `margin` plus the motion since.
  static bool StillApart(const Entry& e, const Relative& now, double margin) {
    if (!e.apart) return false;
    // |(R1 - R0) x + (t1 - t0)| <= |R1 - R0|_F |x| + |t1 - t0| for every point x of B.
    double r2 = 0;
    for (int c = 0; c < 3; ++c) {
      const glm::dvec3 dc = now.rotation[c] - e.pose.rotation[c];
      r2 += glm::dot(dc, dc);
    }
    const double motion = std::sqrt(r2) * e.reach_b + glm::length(now.translation - e.pose.translation);
    return e.separation - motion > margin * (1 + 1e-12) + 1e-12 * e.separation;  // NaN poses: false
  }

  // Records the outcome of a query of the pair at `pose` (b: its B mesh): a certificate when it
  // proved the pair apart.
  static void Record(Entry& e, const MeshBvh& b, const Relative& pose, double separation, double margin) {
    e.apart = separation > margin;
    if (!e.apart) return;
    const BvhNode& root = b.nodes[0];
    e.pose = pose, e.separation = separation, e.reach_b = glm::length(glm::dvec3(root.center)) + double(root.radius);
  }

  static uint64_t Key(const void* model, int g1, int g2) {
    return (reinterpret_cast<uintptr_t>(model) * 0x9E3779B97F4A7C15ull) ^ (uint64_t(uint32_t(g1)) << 32 | uint32_t(g2));
  }

 private:
  static constexpr size_t kMaxEntries = 1 << 14;
  static constexpr size_t kFirstSweep = 64;
  size_t sweep_at_ = kFirstSweep;
  // Drops the entries of freed models (their BVHs expired), whose candidate lists would
  // otherwise stay allocated; amortised O(1) per new entry (the next sweep waits for twice as
  // many entries as the live ones).
  void Sweep() {
    for (auto it = entries_.begin(); it != entries_.end();)
      it = it->second.a.expired() || (it->second.has_b && it->second.b.expired()) ? entries_.erase(it) : std::next(it);
    sweep_at_ = std::max<size_t>(kFirstSweep, 2 * entries_.size());
  }
  static bool Same(const std::weak_ptr<const MeshBvh>& w, const std::shared_ptr<const MeshBvh>& s) {
    return !w.owner_before(s) && !s.owner_before(w);
  }
  std::unordered_map<uint64_t, Entry> entries_;
};

}  // namespace kcbp::plugin
