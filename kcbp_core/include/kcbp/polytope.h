// A convex polytope given both ways: as k half-spaces n_i . x <= d_i and as vertices and faces.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace kcbp {

struct PolytopeFace {
  std::vector<uint32_t> vertices;  // indices into Polytope::vertices, counter-clockwise seen from outside
  uint32_t plane = 0;              // index into Polytope::normals / offsets
};

struct Polytope {
  // H-representation, in the frame of the input points.
  std::vector<glm::dvec3> normals;       // (k) unit outward normals
  std::vector<double> offsets;           // (k) d_i = max over the input of n_i . p
  std::vector<uint32_t> support_index;   // (k) input point attaining d_i (lowest index on ties); empty if not searched
  // V-representation from the half-space intersection.
  std::vector<glm::dvec3> vertices;               // (V)
  std::vector<PolytopeFace> faces;                // (F <= k) one per plane that touches in a polygon
  std::vector<std::vector<uint32_t>> neighbors;   // (V) vertices joined to each vertex by an edge
  std::vector<uint32_t> redundant_planes;         // planes whose face has no area (they touch in a vertex or edge, or not at all)
  double volume = 0.0;

  int k() const { return static_cast<int>(normals.size()); }
};

}  // namespace kcbp
