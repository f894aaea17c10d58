// Meshes generated in code for the collision tests and benchmark: closed, outward-oriented
// (right-hand rule), with known analytic shapes and chordal errors.
#pragma once
#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include <glm/geometric.hpp>

#include "kcbp/mesh_io.h"

namespace kcbp::test {

// Icosahedron subdivided `levels` times, projected onto the sphere: 20 * 4^levels triangles.
// Chordal error (sphere radius minus the distance of a face centre) about r * (edge/r)^2 / 8.
inline TriMesh icosphere(int levels, double r = 1.0) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  TriMesh m;
  m.name = "icosphere";
  m.vertices = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& v : m.vertices) v = glm::normalize(v);
  m.triangles = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.vertices.push_back(glm::normalize(m.vertices[a] + m.vertices[b]));
      return mid[key] = static_cast<uint32_t>(m.vertices.size() - 1);
    };
    std::vector<std::array<uint32_t, 3>> next;
    for (const auto& f : m.triangles) {
      const uint32_t a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      next.push_back({f[0], a, c}), next.push_back({f[1], b, a}), next.push_back({f[2], c, b}), next.push_back({a, b, c});
    }
    m.triangles.swap(next);
  }
  for (auto& v : m.vertices) v *= r;
  return m;
}

// Surface of revolution about z of a closed profile (rho(s), z(s)), s = 0..ns-1 counter-clockwise
// in the (rho, z) half-plane so that normals point outward; nu segments around.
template <class Profile>
TriMesh revolve(int ns, int nu, Profile profile, const char* name) {
  TriMesh m;
  m.name = name;
  for (int i = 0; i < ns; ++i)
    for (int j = 0; j < nu; ++j) {
      const auto [rho, z] = profile(i);
      const double phi = 2 * M_PI * j / nu;
      m.vertices.push_back({rho * std::cos(phi), rho * std::sin(phi), z});
    }
  auto id = [&](int i, int j) { return static_cast<uint32_t>(((i + ns) % ns) * nu + (j + nu) % nu); };
  for (int i = 0; i < ns; ++i)
    for (int j = 0; j < nu; ++j) {
      // (d profile) x (d phi) points inward for a counter-clockwise profile: wind the other way.
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i + 1, j)});
      m.triangles.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
    }
  return m;
}

// Torus about z: tube radius r around a circle of radius R; 2 nu nv triangles.
inline TriMesh torus(double R, double r, int nu, int nv) {
  return revolve(nv, nu, [&](int i) {
    const double th = 2 * M_PI * i / nv;
    return std::pair<double, double>{R + r * std::cos(th), r * std::sin(th)};
  }, "torus");
}

// A thick-walled hemispherical bowl, opening up (+z): outer radius ro, inner ri, the rim at z = 0.
// Closed: outer surface, rim annulus, inner surface.
inline TriMesh bowl(double ro, double ri, int n_arc, int nu) {
  // Profile, counter-clockwise seen with rho to the right and z up: outer arc from the bottom
  // (rho ~ 0) up to the rim, across the rim, then the inner arc back down to the axis.
  std::vector<std::pair<double, double>> prof;
  const double eps = 1e-3;
  for (int i = 0; i <= n_arc; ++i) {
    const double a = -M_PI / 2 + eps + (M_PI / 2 - eps) * i / n_arc;  // -90 deg .. 0
    prof.push_back({ro * std::cos(a), ro * std::sin(a)});
  }
  for (int i = 0; i <= n_arc; ++i) {
    const double a = 0 - (M_PI / 2 - eps) * i / n_arc;
    prof.push_back({ri * std::cos(a), ri * std::sin(a)});
  }
  // revolve closes the profile from the inner bottom back to the outer bottom: a needle-thin
  // tube along the axis (radius ~eps ro), so the surface is closed (genus 1).
  return revolve(static_cast<int>(prof.size()), nu, [&](int i) { return prof[i]; }, "bowl");
}

// Axis-aligned box with half sizes h, each face split into n x n quads (2 n^2 triangles).
inline TriMesh box(glm::dvec3 h, int n = 1) {
  TriMesh m;
  m.name = "box";
  for (int axis = 0; axis < 3; ++axis)
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const uint32_t base = static_cast<uint32_t>(m.vertices.size());
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          glm::dvec3 p;
          p[axis] = sgn * h[axis];
          p[u] = h[u] * (-1 + 2.0 * i / n);
          p[v] = h[v] * (-1 + 2.0 * j / n);
          m.vertices.push_back(p);
        }
      auto id = [&](int i, int j) { return base + static_cast<uint32_t>(i * (n + 1) + j); };
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          // (u, v, axis) is right-handed: u x v = axis; flip for the negative face.
          if (sgn > 0) m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)}), m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
          else m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i + 1, j)}), m.triangles.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
        }
    }
  return m;
}

}  // namespace kcbp::test
