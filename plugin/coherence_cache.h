// The core's CandidateCache (kcbp/collide.h) per pair and thread: near or in contact, the
// triangle pairs (against a primitive, the leaves) a query reached with enlarged cull distances,
// which the next queries run alone while the motion stays within that skin; apart, the
// separation the last query proved, which answers the next ones while the motion stays below
// it. Either way the answer is exactly the query's, bit for bit, whatever the cache holds:
// results stay the same with the thread pool on or off and through mj_copyData and
// mj_resetData, and the cache needs no per-mjData state. It lives per thread (no locking); a
// thread that meets the pair with another mjData's poses only re-proves more often.
//
// An entry is valid for the very meshes it was proven on: it holds weak references to their
// BVHs and compares control blocks, which stay allocated while the entry refers to them, so a
// new model whose BVH reuses a freed one's address can never match a stale entry.
#pragma once
#include <algorithm>
#include <cstdint>
#include <iterator>
#include <memory>
#include <unordered_map>

#include "kcbp/bvh.h"
#include "kcbp/collide.h"

namespace kcbp::plugin {

class CoherenceCache {
 public:
  // What the cache holds for one pair.
  struct Entry {
    std::weak_ptr<const MeshBvh> a, b;
    bool has_b = false;  // b is a mesh (not a primitive, whose b stays empty)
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
