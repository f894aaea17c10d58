#include "kcbp/obb.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace kcbp {
namespace {

// Eigenvectors of a symmetric 3x3 matrix by cyclic Jacobi rotations (Numerical Recipes 11.1),
// as the columns of v. Box axes need not be exact eigenvectors (any orthonormal frame bounds the
// points): sweeps stop once the off-diagonal part is 1e-10 of the diagonal's, a few sweeps.
void symmetric_eigenvectors(double m[3][3], double v[3][3]) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) v[i][j] = i == j;
  for (int sweep = 0; sweep < 16; ++sweep) {
    const double off = m[0][1] * m[0][1] + m[0][2] * m[0][2] + m[1][2] * m[1][2];
    const double scale = m[0][0] * m[0][0] + m[1][1] * m[1][1] + m[2][2] * m[2][2];
    if (!(off > 1e-20 * scale)) break;  // also ends on NaN
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (m[p][q] == 0) continue;
        const double theta = (m[q][q] - m[p][p]) / (2 * m[p][q]);
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1 / std::sqrt(t * t + 1), s = t * c;
        m[p][p] -= t * m[p][q], m[q][q] += t * m[p][q];
        m[p][q] = m[q][p] = 0;
        const int r = 3 - p - q;  // the third index
        const double rp = m[r][p], rq = m[r][q];
        m[r][p] = m[p][r] = c * rp - s * rq;
        m[r][q] = m[q][r] = s * rp + c * rq;
        for (int k = 0; k < 3; ++k) {
          const double vp = v[k][p], vq = v[k][q];
          v[k][p] = c * vp - s * vq, v[k][q] = s * vp + c * vq;
        }
      }
  }
}

}  // namespace

Obb fit_obb(const std::vector<glm::dvec3>& pts, double pad) {
  glm::dvec3 mean(0.0);
  for (const auto& p : pts) mean += p;
  mean /= double(pts.size());
  double cov[3][3] = {}, v[3][3];
  for (const auto& p : pts) {
    const glm::dvec3 d = p - mean;
    for (int c = 0; c < 3; ++c)
      for (int r = c; r < 3; ++r) cov[c][r] += d[c] * d[r];
  }
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < c; ++r) cov[c][r] = cov[r][c];
  symmetric_eigenvectors(cov, v);
  glm::dmat3 axes;
  for (int c = 0; c < 3; ++c) axes[c] = glm::dvec3(v[0][c], v[1][c], v[2][c]);
  if (!(glm::dot(axes[0], axes[0]) > 0.5 && glm::dot(axes[1], axes[1]) > 0.5)) axes = glm::dmat3(1.0);  // NaN input: any frame
  axes[0] = glm::normalize(axes[0]);
  axes[2] = glm::normalize(glm::cross(axes[0], axes[1]));  // right-handed and orthonormal to rounding
  axes[1] = glm::cross(axes[2], axes[0]);
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (const auto& p : pts) {
    const glm::dvec3 s(glm::dot(axes[0], p), glm::dot(axes[1], p), glm::dot(axes[2], p));
    lo = glm::min(lo, s), hi = glm::max(hi, s);
  }
  Obb box;
  const glm::dvec3 mid = 0.5 * (lo + hi);
  box.center = glm::vec3(axes * mid);
  box.axes = glm::mat3(axes);
  // Float rounding of the centre and axes moves a point's projection by at most ~1e-6 of its
  // distance; cull_slop (1e-5 of the mesh's size and coordinates) covers it.
  box.half = glm::vec3(0.5 * (hi - lo) + pad);
  return box;
}

float obb_separation(const Obb& a, const Obb& b, const glm::mat3& r, const glm::vec3& t, float sep) {
  // Ericson, Real-Time Collision Detection 4.4.1: B's axes and centre in A's box frame.
  const glm::mat3 at = glm::transpose(a.axes);
  const glm::mat3 rm = at * (r * b.axes);  // column j: B's axis j in A's box frame
  const glm::vec3 d = at * (r * b.center + t - a.center);
  glm::mat3 ar;
  for (int c = 0; c < 3; ++c)
    for (int w = 0; w < 3; ++w) ar[c][w] = std::abs(rm[c][w]) + 1e-6f;  // near-parallel edges: no zero cross product
  const glm::vec3 &ea = a.half, &eb = b.half;
  for (int i = 0; i < 3; ++i)  // A's axes
    if (const float g = std::abs(d[i]) - (ea[i] + eb[0] * ar[0][i] + eb[1] * ar[1][i] + eb[2] * ar[2][i]); g > sep) return g;
  for (int j = 0; j < 3; ++j)  // B's axes
    if (const float g = std::abs(glm::dot(d, rm[j])) - (ea[0] * ar[j][0] + ea[1] * ar[j][1] + ea[2] * ar[j][2] + eb[j]); g > sep) return g;
  for (int i = 0; i < 3; ++i)  // A's axis i cross B's axis j
    for (int j = 0; j < 3; ++j) {
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const float ra = ea[i1] * ar[j][i2] + ea[i2] * ar[j][i1];
      const float rb = eb[j1] * ar[j2][i] + eb[j2] * ar[j1][i];
      const float dist = std::abs(d[i2] * rm[j][i1] - d[i1] * rm[j][i2]);
      // The cross axis is not unit (|A_i x B_j| <= 1): the gap along it is at least this.
      if (const float g = dist - (ra + rb); g > sep) return g;
    }
  return -INFINITY;
}

bool obb_overlap(const Obb& a, const Obb& b, const glm::mat3& r, const glm::vec3& t, float sep) {
  return !(obb_separation(a, b, r, t, sep) > sep);
}

}  // namespace kcbp
