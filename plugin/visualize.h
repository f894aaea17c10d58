// Drawing a mesh's k-CBP nodes at one BVH depth into MuJoCo's scene, as polytope edges, so that a
// user sees in the viewer how tightly kcbp bounds the mesh (config vis_depth, off by default).
#pragma once
#include <mujoco/mjtype.h>
#include <mujoco/mjvisualize.h>

#include "kcbp/collide.h"

namespace kcbp::plugin {

// Adds line geoms for every node at `depth` (0 = root; deeper than the tree: the leaves), placed
// with the geom's pose (xpos (3), row-major xmat (9)). Stops quietly when the scene is full.
void DrawBvhNodes(const MeshBvh& bvh, const mjtNum* xpos, const mjtNum* xmat, int depth, int geom_id,
                  mjvScene* scn);

}  // namespace kcbp::plugin
