// Pieces every collide overload uses: poses in, contacts out.
#include <cmath>
#include <string>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "collide_internal.h"
#include "kcbp/error.h"

namespace kcbp {

Pose Pose::from_mujoco(const double* xpos, const double* xmat) {
  Pose p;
  p.translation = glm::dvec3(xpos[0], xpos[1], xpos[2]);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p.rotation[c][r] = xmat[3 * r + c];  // glm is column-major
  return p;
}

namespace detail {
namespace {
bool finite(const Pose& p) {
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r)
      if (!std::isfinite(p.rotation[c][r])) return false;
  return std::isfinite(p.translation.x) && std::isfinite(p.translation.y) && std::isfinite(p.translation.z);
}
}  // namespace

RelativePose relative_pose(const Pose& a, const Pose& b, const char* what) {
  if (!finite(a) || !finite(b)) throw InputError(std::string(what) + ": pose is not finite (NaN or infinite entry)");
  RelativePose f;
  const glm::dmat3 at = glm::transpose(a.rotation);  // rotations: inverse = transpose
  f.rotation = at * b.rotation;
  f.translation = at * (b.translation - a.translation);
  return f;
}

void finish_contacts(const std::vector<ContactCandidate>& candidates, const Pose& pose_a, const CollideOptions& o,
                     double spacing, CollideResult& result) {
  reduce_contacts(candidates, o.max_contacts, spacing, result.contacts);
  for (Contact& c : result.contacts) {
    c.pos = pose_a.rotation * c.pos + pose_a.translation;
    c.normal = pose_a.rotation * c.normal;
  }
}

}  // namespace detail
}  // namespace kcbp
