#include "mesh_cache.h"

#include <algorithm>
#include <vector>

namespace kcbp::plugin {

// The key holds the mesh itself, not a hash of it: a hit is the same mesh, never a collision.
std::string MeshBvhCache::Key(const mjModel* m, int mesh, const std::string& build_key) {
  const std::string name = m->names + m->name_meshadr[mesh];
  const int nvert = m->mesh_vertnum[mesh], nface = m->mesh_facenum[mesh];
  const size_t vert_bytes = sizeof(float) * 3 * size_t(nvert), face_bytes = sizeof(int) * 3 * size_t(nface);
  std::string key;
  key.reserve(build_key.size() + name.size() + 2 * sizeof(int) + vert_bytes + face_bytes + 2);
  key += build_key, key += '\0', key += name, key += '\0';
  key.append(reinterpret_cast<const char*>(&nvert), sizeof nvert);
  key.append(reinterpret_cast<const char*>(&nface), sizeof nface);
  key.append(reinterpret_cast<const char*>(m->mesh_vert + 3 * size_t(m->mesh_vertadr[mesh])), vert_bytes);
  key.append(reinterpret_cast<const char*>(m->mesh_face + 3 * size_t(m->mesh_faceadr[mesh])), face_bytes);
  return key;
}

const MeshBvhCache::Built* MeshBvhCache::Find(const std::string& key) {
  auto it = entries_.find(key);
  if (it == entries_.end()) return nullptr;
  it->second.used = ++tick_;
  return &it->second.built;
}

void MeshBvhCache::Insert(std::string key, Built built) {
  Entry e;
  e.bytes = built.bvh->heap_bytes() + key.capacity();
  e.built = std::move(built);
  e.used = ++tick_;
  entries_[std::move(key)] = std::move(e);
  Trim();
}

void MeshBvhCache::Trim() {
  std::vector<std::pair<uint64_t, decltype(entries_)::iterator>> released;
  size_t bytes = 0;
  for (auto it = entries_.begin(); it != entries_.end(); ++it)
    if (Released(it->second)) released.push_back({it->second.used, it}), bytes += it->second.bytes;
  if (bytes <= capacity_) return;
  std::sort(released.begin(), released.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  for (const auto& [used, it] : released) {  // erasing one entry leaves the other iterators valid
    if (bytes <= capacity_) break;
    bytes -= it->second.bytes;
    entries_.erase(it);
  }
}

void MeshBvhCache::Clear() { entries_.clear(); }

void MeshBvhCache::SetCapacity(size_t bytes) {
  capacity_ = bytes;
  Trim();
}

}  // namespace kcbp::plugin
