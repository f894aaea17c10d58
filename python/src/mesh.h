// The Python-side Mesh: an immutable k-CBP BVH shared with every query that uses it.
#pragma once
#include <memory>

#include "kcbp/bvh.h"

namespace kcbp::py {

struct PyMesh {
  std::shared_ptr<const MeshBvh> bvh;  // const and shared: queries from many threads are safe
};

}  // namespace kcbp::py
