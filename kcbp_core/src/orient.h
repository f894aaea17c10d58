// Face orientation of a mesh's triangles, made consistent and outward before a BVH is built over
// them: the contact model reads inside and outside from each face's winding (a vertex is inside
// the other mesh on the inner side of the faces it crosses), so an inside-out mesh, or a piece
// of one whose faces were turned, gave wrong contacts without a word. Not installed.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace kcbp {
class MeshBvh;
}

namespace kcbp::detail {

struct Orientation {
  uint32_t turned = 0;          // faces turned
  uint32_t pieces = 0;          // pieces: triangles connected across edges shared by exactly two
  uint32_t inconsistent = 0;    // pieces whose faces disagreed: the smaller area was turned
  uint32_t non_orientable = 0;  // pieces that no turning makes agree (left as they are)
  bool inside_out = false;      // the closed pieces enclosed a negative volume: every piece was turned
  uint32_t open_turned = 0;     // open pieces turned by orient_open_pieces
  std::vector<uint32_t> piece_of;  // per face
  std::vector<char> piece_open;    // per piece: some edge of it is not shared by exactly two faces
  std::vector<char> piece_decided; // per piece: closed, or non-orientable (orient_open_pieces skips it)
};

// Turns faces (swapping a triangle's last two vertices) so that the two faces of every edge
// shared by exactly two (over welded vertices, `weld`) run it in opposite directions, turning
// the smaller area of a piece that disagrees; then, where the pieces that are closed enclose a
// negative volume together, turns every piece. A piece is closed when each of its edges has
// exactly two faces. A closed shell inside another (a hollow part's inner wall) keeps its
// inward winding: only the sum decides. Open meshes without a closed piece keep their
// overall orientation (a lone sheet has no inside to tell).
// adj_begin / adj: the welded vertices' sorted neighbour lists (MeshBvh's).
Orientation orient_faces(const std::vector<glm::dvec3>& vertices, const std::vector<uint32_t>& weld,
                         const std::vector<uint32_t>& adj_begin, const std::vector<uint32_t>& adj,
                         std::vector<std::array<uint32_t, 3>>& triangles);

// Then, with the BVH built, each open piece (a mesh with holes, a thin shell missing a face) by
// ray parity: a ray from a face along its normal that crosses the mesh an odd number of times
// started inward. Sampled faces vote by area; a piece turns where the inward area is more than
// twice the outward (a lone sheet, whose rays cross nothing, keeps its winding). Turns the faces
// of `b` in place with their normals (the node volumes do not depend on winding); returns the
// faces turned.
uint32_t orient_open_pieces(MeshBvh& b, Orientation& o);

}  // namespace kcbp::detail
