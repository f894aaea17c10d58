#include "kcbp/approx_hull.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <system_error>
#include <thread>
#include <array>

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

// The grid over the principal plane: a point's cell and its coordinates along the axes.
struct Frame {
  glm::dvec3 centroid, u, v, w;
  double lo[2], scale[2];  // scale 0: zero extent, every point in cell 0
  int grid;
  int cell(double x, int axis) const {
    const double c = (x - lo[axis]) * scale[axis];
    return !(c > 0) ? 0 : c >= grid - 1 ? grid - 1 : static_cast<int>(c);  // !(c > 0) also catches NaN
  }
};

// The extreme points found so far: per cell the lowest and highest w, per v-row the lowest and
// highest u, per u-column the lowest and highest v; each the first point reaching its value.
struct Extremes {
  static constexpr uint32_t kNone = 0xffffffffu;
  struct Slot {
    double value;
    uint32_t index = kNone;
  };
  std::vector<Slot> wmin, wmax, umin, umax, vmin, vmax;
  explicit Extremes(int grid)
      : wmin(size_t(grid) * grid, {INFINITY}), wmax(size_t(grid) * grid, {-INFINITY}), umin(grid, {INFINITY}),
        umax(grid, {-INFINITY}), vmin(grid, {INFINITY}), vmax(grid, {-INFINITY}) {}
  static void take_min(Slot& s, double x, uint32_t i) { if (x < s.value) s.value = x, s.index = i; }
  static void take_max(Slot& s, double x, uint32_t i) { if (x > s.value) s.value = x, s.index = i; }
  void scan(const std::vector<glm::dvec3>& points, size_t begin, size_t end, const Frame& f) {
    for (size_t i = begin; i < end; ++i) {
      const glm::dvec3 d = points[i] - f.centroid;
      const double a = glm::dot(d, f.u), b = glm::dot(d, f.v), c = glm::dot(d, f.w);
      const int cu = f.cell(a, 0), cv = f.cell(b, 1);
      const size_t k = static_cast<size_t>(cu) * f.grid + cv;
      const uint32_t id = static_cast<uint32_t>(i);
      take_min(wmin[k], c, id), take_max(wmax[k], c, id);
      take_min(umin[cv], a, id), take_max(umax[cv], a, id);
      take_min(vmin[cu], b, id), take_max(vmax[cu], b, id);
    }
  }
  // Another range's extremes, from points after all of this one's: ties keep this one's.
  void merge(const Extremes& later) {
    auto lists = [](auto& e) { return std::array{&e.wmin, &e.wmax, &e.umin, &e.umax, &e.vmin, &e.vmax}; };
    const auto mine = lists(*this);
    const auto theirs = lists(later);
    for (size_t l = 0; l < mine.size(); ++l)
      for (size_t j = 0; j < mine[l]->size(); ++j) {
        const Slot& o = (*theirs[l])[j];
        if (o.index == kNone) continue;
        if (l % 2 == 0) take_min((*mine[l])[j], o.value, o.index);
        else take_max((*mine[l])[j], o.value, o.index);
      }
  }
};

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

ApproxHull approximate_hull(const std::vector<glm::dvec3>& points, int grid, unsigned threads) {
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
  // v of every u-column (the thesis's two extra rows and columns). The extremes of w over all
  // points are among the cells' (the first point of a cell's extreme is the first overall).
  Extremes all(grid);
  const Frame frame{centroid, u, v, w, {lo[0], lo[1]}, {hi[0] > lo[0] ? grid / (hi[0] - lo[0]) : 0.0, hi[1] > lo[1] ? grid / (hi[1] - lo[1]) : 0.0}, grid};
  // Two or more threads over consecutive ranges for large inputs, merged in range order so
  // that ties go to the first point as in one pass (measured: this pass was a fifth of a
  // 1M-point build on one thread).
  if (threads == 0) threads = n < (size_t(1) << 17) ? 1u : std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
  threads = static_cast<unsigned>(std::min<size_t>(threads, std::max<size_t>(1, n)));  // no empty ranges
  if (threads <= 1) {
    all.scan(points, 0, n, frame);
  } else {
    std::vector<Extremes> part(threads, Extremes(grid));
    std::vector<std::thread> pool;
    pool.reserve(threads);
    for (unsigned t = 1; t < threads; ++t) {
      auto range = [&, t] { part[t].scan(points, n * t / threads, n * (t + 1) / threads, frame); };
      try {
        pool.emplace_back(range);
      } catch (const std::system_error&) {
        range();  // no thread to be had (a process at its limit): this range here
      }
    }
    part[0].scan(points, 0, n / threads, frame);
    for (auto& th : pool) th.join();
    for (const Extremes& e : part) all.merge(e);
  }
  std::vector<uint32_t> chosen;
  for (const auto* list : {&all.wmin, &all.wmax, &all.umin, &all.umax, &all.vmin, &all.vmax})
    for (const Extremes::Slot& s : *list)
      if (s.index != Extremes::kNone) chosen.push_back(s.index);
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
