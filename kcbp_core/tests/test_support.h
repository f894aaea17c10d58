// Shared helpers for kcbp_core's tests: tolerances, shipped models, generated point sets.
#pragma once
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <unistd.h>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace kcbp::test {

// The one place tolerances come from: a relative epsilon for double geometry, scaled by a length.
inline double tol(double length_scale, double rel = 1e-9) { return rel * length_scale; }

// The shipped meshes (models/meshes), found through KCBP_MODELS as ctest sets it.
inline std::string models_dir() {
  const char* env = std::getenv("KCBP_MODELS");
  return env ? env : "models";
}
inline std::vector<std::string> shipped_meshes() {
  std::vector<std::string> out;
  const std::filesystem::path dir = std::filesystem::path(models_dir()) / "meshes";
  if (!std::filesystem::exists(dir)) return out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".obj" || ext == ".stl" || ext == ".ply" || ext == ".off") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

inline std::vector<glm::dvec3> random_cloud(size_t n, unsigned seed, double scale = 1.0, glm::dvec3 centre = glm::dvec3(0.0)) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, scale);
  std::vector<glm::dvec3> p(n);
  for (auto& q : p) q = centre + glm::dvec3(g(rng), g(rng), g(rng));
  return p;
}

inline std::vector<glm::dvec3> cube_corners(double h = 1.0) {
  std::vector<glm::dvec3> p;
  for (int i = 0; i < 8; ++i) p.emplace_back(i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h);
  return p;
}

// A temporary file that is removed when the object goes away.
struct TempFile {
  std::string path;
  explicit TempFile(const std::string& name, const std::string& contents);
  ~TempFile() { std::filesystem::remove(path); }
};
inline TempFile::TempFile(const std::string& name, const std::string& contents) {
  path = (std::filesystem::temp_directory_path() / ("kcbp_test_" + std::to_string(::getpid()) + "_" + name)).string();
  FILE* f = std::fopen(path.c_str(), "wb");
  std::fwrite(contents.data(), 1, contents.size(), f);
  std::fclose(f);
}

}  // namespace kcbp::test
