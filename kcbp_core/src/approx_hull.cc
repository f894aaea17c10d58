#include "kcbp/approx_hull.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "kcbp/error.h"

namespace kcbp {
namespace {

// Eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations; converges in a
// handful of sweeps. Columns of out_vectors are the eigenvectors.
void symmetric_eigen(glm::dmat3 a, glm::dvec3& out_values, glm::dmat3& out_vectors) {
  glm::dmat3 v(1.0);
  for (int sweep = 0; sweep < 50; ++sweep) {
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    const double diag = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
    if (off <= 1e-30 * diag || off == 0.0) break;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0.0) continue;
        const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);  // a[p][q] != 0 checked above
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        glm::dmat3 r(1.0);
        r[p][p] = c, r[q][q] = c, r[q][p] = s, r[p][q] = -s;  // glm is column-major: r[col][row]
        a = glm::transpose(r) * a * r;
        v = v * r;
      }
  }
  out_values = glm::dvec3(a[0][0], a[1][1], a[2][2]);
  out_vectors = v;
}

}  // namespace

void principal_axes(const std::vector<glm::dvec3>& points, glm::dmat3& out_axes, glm::dvec3& out_centroid) {
  glm::dvec3 c(0.0);
  for (const auto& p : points) c += p;
  c /= std::max<double>(1.0, static_cast<double>(points.size()));
  glm::dmat3 cov(0.0);
  for (const auto& p : points) {
    const glm::dvec3 d = p - c;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) cov[i][j] += d[i] * d[j];
  }
  glm::dvec3 values;
  glm::dmat3 vectors;
  symmetric_eigen(cov, values, vectors);
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int a, int b) { return values[a] > values[b]; });
  for (int i = 0; i < 3; ++i) out_axes[i] = glm::normalize(vectors[order[i]]);
  // A right-handed frame, so that "outward" keeps its meaning in grid coordinates.
  out_axes[2] = glm::cross(out_axes[0], out_axes[1]);
  out_centroid = c;
}

ApproxHull approximate_hull(const std::vector<glm::dvec3>& points, int grid) {
  if (grid < 1) throw InputError("approximate hull: grid must be at least 1, got " + std::to_string(grid));
  ApproxHull out;
  const size_t n = points.size();
  // Axes and grid bounds only need to be roughly right (points past the bounds are clamped into
  // the border cells, and every chosen point is still an input point), so they come from a
  // subsample of at most ~16k points: one full pass over the input remains.
  const size_t stride = std::max<size_t>(1, n / 16384);
  std::vector<glm::dvec3> sample;
  sample.reserve(n / stride + 1);
  for (size_t i = 0; i < n; i += stride) sample.push_back(points[i]);
  glm::dvec3 centroid;
  principal_axes(sample, out.axes, centroid);
  const glm::dvec3 u = out.axes[0], v = out.axes[1], w = out.axes[2];
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (const auto& p : sample) {
    const double a = glm::dot(p - centroid, u), b = glm::dot(p - centroid, v);
    lo[0] = std::min(lo[0], a), hi[0] = std::max(hi[0], a), lo[1] = std::min(lo[1], b), hi[1] = std::max(hi[1], b);
  }
  // Cells over (u, v): the extreme w per cell, plus the extreme u of every v-row and the extreme
  // v of every u-column (the thesis's two extra rows and columns), plus the axis extremes.
  constexpr uint32_t kNone = 0xffffffffu;
  const size_t cells = static_cast<size_t>(grid) * grid;
  struct Slot {
    double value;
    uint32_t index = kNone;
  };
  std::vector<Slot> wmin(cells, {INFINITY}), wmax(cells, {-INFINITY}), umin(grid, {INFINITY}), umax(grid, {-INFINITY}),
      vmin(grid, {INFINITY}), vmax(grid, {-INFINITY}), wlow(1, {INFINITY}), whigh(1, {-INFINITY});
  const double su = hi[0] > lo[0] ? grid / (hi[0] - lo[0]) : 0.0;  // zero extent: every point in cell 0
  const double sv = hi[1] > lo[1] ? grid / (hi[1] - lo[1]) : 0.0;
  auto cell = [grid](double x, double lo_x, double s) {
    const double c = (x - lo_x) * s;
    return !(c > 0) ? 0 : c >= grid - 1 ? grid - 1 : static_cast<int>(c);  // !(c > 0) also catches NaN
  };
  auto take_min = [](Slot& s, double x, size_t i) { if (x < s.value) s.value = x, s.index = static_cast<uint32_t>(i); };
  auto take_max = [](Slot& s, double x, size_t i) { if (x > s.value) s.value = x, s.index = static_cast<uint32_t>(i); };
  for (size_t i = 0; i < n; ++i) {
    const glm::dvec3 d = points[i] - centroid;
    const double a = glm::dot(d, u), b = glm::dot(d, v), c = glm::dot(d, w);
    const int cu = cell(a, lo[0], su), cv = cell(b, lo[1], sv);
    const size_t k = static_cast<size_t>(cu) * grid + cv;
    take_min(wmin[k], c, i), take_max(wmax[k], c, i);
    take_min(umin[cv], a, i), take_max(umax[cv], a, i);
    take_min(vmin[cu], b, i), take_max(vmax[cu], b, i);
    take_min(wlow[0], c, i), take_max(whigh[0], c, i);
  }
  std::vector<uint32_t> chosen;
  for (auto* list : {&wmin, &wmax, &umin, &umax, &vmin, &vmax, &wlow, &whigh})
    for (const Slot& s : *list)
      if (s.index != kNone) chosen.push_back(s.index);
  std::sort(chosen.begin(), chosen.end());
  chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  out.extreme_points = chosen;

  std::vector<glm::dvec3> extremes;
  extremes.reserve(chosen.size());
  for (uint32_t i : chosen) extremes.push_back(points[i]);
  out.hull = exact_hull(extremes, "approximate hull");
  for (auto& s : out.hull.source) s = chosen[s];  // report input indices, not extreme-list ones
  return out;
}

}  // namespace kcbp
