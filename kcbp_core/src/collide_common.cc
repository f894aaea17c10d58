// Pieces every collide overload uses: poses in, contacts out.
#include <algorithm>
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

// Every query assumes rigid poses (inverse = transpose, normals stay unit): a matrix that is not a
// rotation would give silently wrong contacts (found by fuzzing with a quaternion whose squares
// underflow). 1e-6 leaves room for poses accumulated in float.
bool is_rotation(const glm::dmat3& r) {
  const glm::dmat3 e = glm::transpose(r) * r - glm::dmat3(1.0);
  double worst = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) worst = std::max(worst, std::fabs(e[i][j]));
  return worst <= 1e-6 && glm::determinant(r) > 0;
}

RelativePose relative_pose(const Pose& a, const Pose& b, const char* what) {
  if (!finite(a) || !finite(b)) throw InputError(std::string(what) + ": pose is not finite (NaN or infinite entry)");
  if (!is_rotation(a.rotation) || !is_rotation(b.rotation))
    throw InputError(std::string(what) + ": pose rotation is not a rotation matrix (R^T R != I or det <= 0)");
  RelativePose f;
  const glm::dmat3 at = glm::transpose(a.rotation);  // rotations: inverse = transpose
  f.rotation = at * b.rotation;
  f.translation = at * (b.translation - a.translation);
  return f;
}

void clear_result(CollideResult& out) {
  out.intersect = false;
  out.contacts.clear();
  out.pairs.clear();
  out.stats = QueryStats{};
  out.separation = 0.0;
}

void check_options(const CollideOptions& o, const char* what) {
  const std::string w(what);
  if (!(o.margin >= 0) || !std::isfinite(o.margin)) throw InputError(w + ": margin must be finite and >= 0, got " + std::to_string(o.margin));
  if (o.max_contacts < 1) throw InputError(w + ": max_contacts must be >= 1, got " + std::to_string(o.max_contacts));
  if (!(o.persist >= 0) || !std::isfinite(o.persist)) throw InputError(w + ": persist must be finite and >= 0, got " + std::to_string(o.persist));
  if (!(o.track >= 0) || !std::isfinite(o.track)) throw InputError(w + ": track must be finite and >= 0, got " + std::to_string(o.track));
}

void remember_contacts(const std::vector<Contact>& contacts, const RelativePose& f, const CollideOptions& o, ContactMemory& memory) {
  memory.count = std::min(static_cast<int>(contacts.size()), ContactMemory::kMax);
  for (int k = 0; k < memory.count; ++k) {
    const Contact& c = contacts[k];
    memory.in_a[k] = c.pos, memory.in_b[k] = f.apply_inverse(c.pos);
    memory.normal[k] = c.normal, memory.dist[k] = c.dist, memory.tri_a[k] = c.tri_a, memory.tri_b[k] = c.tri_b;
    memory.vert_a[k] = c.vert_a, memory.vert_b[k] = c.vert_b;
  }
  memory.posed = true, memory.rotation = f.rotation, memory.translation = f.translation;
  memory.last_rotation = f.rotation, memory.last_translation = f.translation;
  memory.margin = o.margin, memory.max_contacts = o.max_contacts;
}

void to_world(std::vector<Contact>& contacts, const Pose& pose_a) {
  for (Contact& c : contacts) {
    c.pos = pose_a.rotation * c.pos + pose_a.translation;
    c.normal = pose_a.rotation * c.normal;
  }
}

void finish_contacts(const std::vector<ContactCandidate>& candidates, const Pose& pose_a, const CollideOptions& o,
                     double spacing, CollideResult& result, const RelativePose& f, double size, ContactMemory* memory) {
  if (!memory || !remembered_contacts(candidates, o.max_contacts, spacing, f, size, *memory, result.contacts))
    reduce_contacts(candidates, o.max_contacts, spacing, result.contacts);
  if (memory) remember_contacts(result.contacts, f, o, *memory);
  to_world(result.contacts, pose_a);
}

}  // namespace detail
}  // namespace kcbp
