#include "kcbp/build.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "kcbp/approx_hull.h"
#include "kcbp/error.h"
#include "kcbp/halfspace.h"
#include "kcbp/hull.h"
#include "kcbp/kdop.h"
#include "kcbp/mesh_io.h"
#include "kcbp/sphere_partition.h"

namespace kcbp {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }


void search_supports(const std::vector<glm::dvec3>& points, Polytope& io, const SupportSearch& search) {
  SupportProblem problem;
  problem.points = points.data();
  problem.num_points = points.size();
  problem.normals = io.normals.data();
  problem.num_normals = io.normals.size();
  SupportResult result;
  search.search(problem, result);
  io.offsets = result.offset;
  io.support_index = result.index;
}

// A point strictly inside every plane: the mean of the distinct support points is inside the
// polytope; when it lies on a plane (degenerate supports) the mean of all points is used, which is
// strictly inside the hull of a set that spans volume.
glm::dvec3 interior_point(const std::vector<glm::dvec3>& points, const Polytope& p) {
  std::vector<uint32_t> ids = p.support_index;
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  glm::dvec3 c(0.0);
  for (uint32_t i : ids) c += points[i];
  c /= static_cast<double>(ids.size());  // k >= 4 supports, at least one distinct
  double scale = 0.0, slack = INFINITY;
  for (size_t i = 0; i < p.normals.size(); ++i) {
    const double s = p.offsets[i] - glm::dot(p.normals[i], c);
    slack = std::min(slack, s);
    scale = std::max(scale, std::fabs(s));
  }
  if (slack > 1e-9 * scale) return c;
  c = glm::dvec3(0.0);
  for (const auto& q : points) c += q;
  return c / static_cast<double>(points.size());
}

Polytope polytope_of(const std::vector<glm::dvec3>& points, std::vector<glm::dvec3> normals, const SupportSearch& search) {
  Polytope p;
  p.normals = std::move(normals);
  search_supports(points, p, search);
  intersect_halfspaces(p, interior_point(points, p));
  return p;
}

// The tangent direction that tilting plane (n, d) should take to shrink the polytope, given its
// face centroid g: away from the touching points towards g. When several points touch (a plateau:
// the plane lies on a hull face) the plane can pivot about any of them, so the first-order gain is
// g's distance from the touching points' hull within the plane; inside it no tilt helps.
glm::dvec3 pivot_direction(const std::vector<glm::dvec3>& proxy, const glm::dvec3& n, double d, const glm::dvec3& g) {
  glm::dvec3 u = std::fabs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  u = glm::normalize(u - n * glm::dot(n, u));
  const glm::dvec3 v = glm::cross(n, u);
  double size = 0.0;
  for (const auto& q : proxy) size = std::max(size, std::fabs(glm::dot(n, q)));
  const double touch = 1e-9 * std::max(size, std::fabs(d));  // same length scale as the intersection's
  struct P2 { double x, y; };
  std::vector<P2> pts;
  for (const auto& q : proxy)
    if (glm::dot(n, q) >= d - touch) pts.push_back({glm::dot(u, q), glm::dot(v, q)});
  const P2 gp{glm::dot(u, g), glm::dot(v, g)};
  // Andrew's monotone chain for the touching points' hull (counter-clockwise).
  std::sort(pts.begin(), pts.end(), [](const P2& a, const P2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  auto cross = [](const P2& o, const P2& a, const P2& b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); };
  std::vector<P2> h(2 * pts.size() + 1);
  size_t m = 0;
  for (size_t i = 0; i < pts.size(); h[m++] = pts[i++])
    while (m >= 2 && cross(h[m - 2], h[m - 1], pts[i]) <= 0) --m;
  for (size_t i = pts.size() - 1, lower = m + 1; i-- > 0; h[m++] = pts[i])
    while (m >= lower && cross(h[m - 2], h[m - 1], pts[i]) <= 0) --m;
  if (m > 1) --m;  // the last point repeats the first
  h.resize(m);
  if (h.empty()) return glm::dvec3(0.0);
  bool inside = h.size() >= 3;
  for (size_t i = 0; i < h.size() && inside; ++i) inside = cross(h[i], h[(i + 1) % h.size()], gp) >= 0;
  if (inside) return glm::dvec3(0.0);
  P2 best = h[0];
  double best_d2 = INFINITY;
  for (size_t i = 0; i < h.size(); ++i) {
    const P2 a = h[i], b = h[(i + 1) % h.size()];
    const double ex = b.x - a.x, ey = b.y - a.y, len2 = ex * ex + ey * ey;
    const double s = len2 > 0 ? std::clamp(((gp.x - a.x) * ex + (gp.y - a.y) * ey) / len2, 0.0, 1.0) : 0.0;  // len2 > 0 guards
    const P2 c{a.x + s * ex, a.y + s * ey};
    const double d2 = (gp.x - c.x) * (gp.x - c.x) + (gp.y - c.y) * (gp.y - c.y);
    if (d2 < best_d2) best_d2 = d2, best = c;
  }
  return (gp.x - best.x) * u + (gp.y - best.y) * v;
}

// Refinement beyond the thesis: gradient descent on the polytope's volume over the normals,
// evaluated on the approximate hull's vertices (a few hundred points). Pivoting plane i about its
// support point p_i, dV/dn_i = -A_i (g_i - p_i) with A_i the face's area and g_i its centroid, so
// moving n_i towards (g_i - p_i) shrinks the volume. Planes that lost their face are re-aimed at
// the polytope's vertex sticking out furthest beyond the points. A step is kept only when the
// volume drops; the step grows on success and halves on failure.
std::vector<glm::dvec3> refine_normals(const std::vector<glm::dvec3>& proxy, std::vector<glm::dvec3> normals, int iterations,
                                       double* out_volume) {
  *out_volume = INFINITY;
  if (iterations <= 0) return normals;  // the thesis's normals: no polytope to make (measured: 0.3 ms of a 2-3 ms mesh build)
  const auto search = make_cpu_reference_search();
  Polytope best;
  try {
    best = polytope_of(proxy, normals, *search);
  } catch (const InputError&) {
    return normals;
  }
  glm::dvec3 centre(0.0);
  for (const auto& q : proxy) centre += q;
  centre /= static_cast<double>(proxy.size());
  double step = 0.2;  // largest rotation of any normal in one step, radians
  for (int it = 0; it < iterations && step > 1e-4; ++it) {
    std::vector<glm::dvec3> trial = best.normals;
    std::vector<glm::dvec3> dir(trial.size(), glm::dvec3(0.0));
    double longest = 0.0;
    for (const auto& f : best.faces) {
      double area = 0.0;
      glm::dvec3 g(0.0);
      const glm::dvec3 o = best.vertices[f.vertices[0]];
      for (size_t i = 1; i + 1 < f.vertices.size(); ++i) {
        const glm::dvec3 b = best.vertices[f.vertices[i]], c = best.vertices[f.vertices[i + 1]];
        const double a = 0.5 * glm::length(glm::cross(b - o, c - o));
        area += a, g += a * (o + b + c) / 3.0;
      }
      if (area <= 0) continue;
      g /= area;
      const glm::dvec3 n = best.normals[f.plane];
      const glm::dvec3 t = pivot_direction(proxy, n, best.offsets[f.plane], g);
      dir[f.plane] = area * t;
      longest = std::max(longest, glm::length(dir[f.plane]));
    }
    if (longest <= 0) break;
    for (size_t i = 0; i < trial.size(); ++i) trial[i] = glm::normalize(trial[i] + (step / longest) * dir[i]);
    // Re-aim planes without a face at the vertex that sticks out most beyond the proxy points
    // (found once: it is the same for every such plane, and each search costs vertices x points).
    if (!best.redundant_planes.empty()) {
      double worst = 0.0;
      glm::dvec3 aim(0.0);
      for (const auto& v : best.vertices) {
        const glm::dvec3 u = glm::normalize(v - centre);
        double support = -INFINITY;
        for (const auto& q : proxy) support = std::max(support, glm::dot(u, q));
        const double excess = glm::dot(u, v) - support;
        if (excess > worst) worst = excess, aim = u;
      }
      if (worst > 0)
        for (uint32_t r : best.redundant_planes) trial[r] = aim;
    }
    try {
      Polytope candidate = polytope_of(proxy, trial, *search);
      if (candidate.volume < best.volume) {
        best = std::move(candidate);
        step *= 1.25;
        continue;
      }
    } catch (const InputError&) {
      // The trial lost boundedness: treat it as a failed step.
    }
    step *= 0.5;
  }
  *out_volume = best.volume;
  return best.normals;
}

int resolve_keep(const BuildOptions& o) { return o.keep >= 0 ? o.keep : std::min(6, o.k / 4); }

}  // namespace

void check_build_options(const BuildOptions& o) {
  if (o.k < 4 || o.k > 1024) throw InputError("option k must be an integer in [4, 1024], got " + std::to_string(o.k));
  if (o.keep < -1 || o.keep > o.k)
    throw InputError("option a (keep) must be in [0, k=" + std::to_string(o.k) + "], got " + std::to_string(o.keep));
  if (o.grid < 1 || o.grid > 1000) throw InputError("option grid (xi) must be an integer in [1, 1000], got " + std::to_string(o.grid));
  if (o.refine_iterations < 0 || o.refine_iterations > 100000)
    throw InputError("option refine must be in [0, 100000], got " + std::to_string(o.refine_iterations));
}

void check_point_set(const std::vector<glm::dvec3>& points, const std::string& what) {
  if (points.empty()) throw InputError(what + ": no points");
  // Volumes go as length cubed: beyond these bounds they overflow or underflow a double.
  constexpr double kLargest = 1e100, kSmallestExtent = 1e-100;
  // One pass over the points for the usual case, every coordinate within kLargest (which a NaN or
  // an infinity fails), with their bounds; where one is not, the checks below in their order name
  // the first point at fault (measured: the separate passes were 12% of a 1M-point build).
  bool outside = false;
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (const glm::dvec3& p : points) {
    outside |= !(std::fabs(p.x) <= kLargest) | !(std::fabs(p.y) <= kLargest) | !(std::fabs(p.z) <= kLargest);
    lo = glm::min(lo, p), hi = glm::max(hi, p);
  }
  if (outside) check_finite(points, what);
  if (points.size() < 4 || !spans_volume(points))
    throw InputError(what + ": the set has no volume (fewer than 4 affinely independent points: flat, collinear or repeated)");
  if (outside)
    for (size_t i = 0; i < points.size(); ++i) {
      const glm::dvec3& p = points[i];
      if (std::fabs(p.x) > kLargest || std::fabs(p.y) > kLargest || std::fabs(p.z) > kLargest)
        throw InputError(what + ": vertex " + std::to_string(i) + " has a coordinate beyond 1e100 (kcbp's limit; scale the input)");
    }
  if (glm::length(hi - lo) < kSmallestExtent)
    throw InputError(what + ": the set is smaller than 1e-100 across (kcbp's limit; scale the input)");
}

namespace {

// build_from_normals on points already checked.
BuildResult from_normals(const std::vector<glm::dvec3>& points, std::vector<glm::dvec3> normals, const SupportSearch* search) {
  BuildResult out;
  out.polytope.normals = std::move(normals);
  auto t0 = Clock::now();
  search_supports(points, out.polytope, search ? *search : default_cpu_search());
  out.timings.search_ms = ms_since(t0);
  t0 = Clock::now();
  intersect_halfspaces(out.polytope, interior_point(points, out.polytope));
  out.timings.intersect_ms = ms_since(t0);
  return out;
}

}  // namespace

BuildResult build_from_normals(const std::vector<glm::dvec3>& points, std::vector<glm::dvec3> normals,
                               const SupportSearch* search, const std::string& what) {
  check_point_set(points, what);
  return from_normals(points, std::move(normals), search);
}

namespace {

// Steps 1-3 of build_kcbp, with their timings and statistics.
struct Normals {
  std::vector<glm::dvec3> normals;
  double approx_ms = 0, kmeans_ms = 0, refine_ms = 0;
  KmeansStatus kmeans;
  int faces = 0;
};

Normals make_normals(const std::vector<glm::dvec3>& points, const BuildOptions& options, const std::string& what) {
  check_build_options(options);
  check_point_set(points, what);
  Normals out;
  auto t0 = Clock::now();
  ApproxHull approx;
  try {
    approx = approximate_hull(points, options.grid);
  } catch (const InputError&) {
    // The grid extremes can all lie in one plane while the set does not (one point off a
    // tilted plane, hidden inside its cell's range): use the exact hull instead.
    approx.hull = exact_hull(points, what.c_str());
    approx.extreme_points = approx.hull.source;
  }
  out.approx_ms = ms_since(t0);
  t0 = Clock::now();
  const std::vector<HullFace> faces = approx.hull.merged_faces();
  out.normals = cluster_normals(faces, options.k, resolve_keep(options), options.kmeans, &out.kmeans);
  out.faces = static_cast<int>(faces.size());
  out.kmeans_ms = ms_since(t0);
  t0 = Clock::now();
  double volume = INFINITY;
  out.normals = refine_normals(approx.hull.points, out.normals, options.refine_iterations, &volume);
  out.refine_ms = ms_since(t0);
  return out;
}

}  // namespace

std::vector<glm::dvec3> kcbp_normals(const std::vector<glm::dvec3>& points, const BuildOptions& options, const std::string& what) {
  return make_normals(points, options, what).normals;
}

BuildResult build_kcbp(const std::vector<glm::dvec3>& points, const BuildOptions& options, const std::string& what) {
  Normals made = make_normals(points, options, what);  // checks the points: the steps below need not
  const std::vector<glm::dvec3>& normals = made.normals;
  BuildResult out;
  try {
    out = from_normals(points, normals, options.search);
  } catch (const InputError&) {
    // k-means can leave a direction uncovered when the hull has few faces: the equal-area
    // normals always surround the origin, so they bound any set double precision can resolve.
    try {
      out = from_normals(points, equal_area_normals(options.k), options.search);
    } catch (const InputError& e) {
      throw InputError(what + ": cannot bound this point set: " + e.what());
    }
  }
  // Where a k-DOP of the same k exists it competes on the real points: on box-like shapes the
  // axis slabs can beat clustered normals by a hair, and a k-CBP should never lose to them.
  if (options.k == 6 || options.k == 14 || options.k == 18 || options.k == 26) {
    BuildResult dop = from_normals(points, kdop_normals(options.k), options.search);
    if (dop.polytope.volume < out.polytope.volume) {
      dop.timings.search_ms += out.timings.search_ms, dop.timings.intersect_ms += out.timings.intersect_ms;
      out = std::move(dop);
    } else {
      out.timings.search_ms += dop.timings.search_ms, out.timings.intersect_ms += dop.timings.intersect_ms;
    }
  }
  out.timings.approx_hull_ms = made.approx_ms;
  out.timings.kmeans_ms = made.kmeans_ms;
  out.timings.refine_ms = made.refine_ms;
  out.kmeans = made.kmeans;
  out.approx_hull_faces = made.faces;
  return out;
}

BuildResult build_kdop(const std::vector<glm::dvec3>& points, int k, const std::string& what, const SupportSearch* search) {
  return build_from_normals(points, kdop_normals(k), search, what);
}

BuildResult build_equal_area(const std::vector<glm::dvec3>& points, int k, const std::string& what, const SupportSearch* search) {
  if (k < 4 || k > 1024) throw InputError("option k must be an integer in [4, 1024], got " + std::to_string(k));
  return build_from_normals(points, equal_area_normals(k), search, what);
}

}  // namespace kcbp
