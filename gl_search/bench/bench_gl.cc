// kcbp_bench_gl: thesis tables 2.1 and 2.2 for the support search, measured in one run.
//   Table 2.1: time per search for k = 6..206 on a small mesh (the thesis's Apple, 8118 points;
//   here cheese_8kv) and a 1M-point cloud (its Bugatti, 1010815 points): cpu reference, cpu fast,
//   depth buffer, ping-pong, compute, with speedups as ratios.
//   Table 2.2: the vectorised CPU search (standing in for Karlsson et al.'s SSE method) against the
//   best GL backend on every classic mesh and the 1M cloud.
// Ratios matter, not absolutes: every number of one table comes from the same run and machine.
//
// kcbp_bench_gl [--full] [--gl auto|egl|egl-device|egl-surfaceless|osmesa] [--reps N] [--meshes DIR]
//   default: short (under ~2 minutes on 2 cores with llvmpipe); --full: every k on the 1M cloud
//   and the depth-buffer search at every size.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "kcbp/backends.h"
#include "kcbp/error.h"
#include "kcbp/gl_search.h"
#include "kcbp/mesh_io.h"

namespace {

using kcbp::SupportProblem;
using kcbp::SupportResult;
using kcbp::SupportSearch;

const std::vector<size_t> kThesisK = {6, 16, 26, 36, 46, 56, 66, 76, 86, 106, 136, 156, 186, 206};

struct Options {
  bool full = false;
  std::string gl = "auto";
  int reps = 3;
  std::string meshes = "../shared/meshes/classic";
};

std::vector<glm::dvec3> random_normals(size_t k, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss;
  std::vector<glm::dvec3> out(k);
  for (auto& n : out) n = glm::normalize(glm::dvec3(gauss(rng), gauss(rng), gauss(rng)));
  return out;
}

std::vector<glm::dvec3> cloud(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss;
  std::vector<glm::dvec3> out(n);
  for (auto& p : out) p = glm::dvec3(gauss(rng), gauss(rng), 0.3 * gauss(rng));  // a flattened blob
  return out;
}

// Median milliseconds of `reps` searches after one warm-up (which sizes GL buffers). A search
// slower than 1 s is timed once. Also checks the answer against `want` when given.
double time_search(const SupportSearch& s, const SupportProblem& p, int reps, const SupportResult* want, bool* out_ok) {
  SupportResult r;
  auto once = [&] {
    const auto t0 = std::chrono::steady_clock::now();
    s.search(p, r);
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  double first = once();
  if (want && out_ok) *out_ok = *out_ok && r.index == want->index;
  if (first > 1000) return first;
  std::vector<double> t;
  for (int i = 0; i < reps; ++i) t.push_back(once());
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

struct Backends {
  std::unique_ptr<SupportSearch> reference, fast;
  std::map<std::string, std::unique_ptr<SupportSearch>> gl;  // name -> search, missing when unavailable
};

Backends make_backends(const Options& o) {
  Backends b;
  b.reference = kcbp::make_cpu_reference_search();
  b.fast = kcbp::make_cpu_fast_search();
  for (const char* name : {"gl-zbuffer", "gl-pingpong", "gl-compute"}) {
    kcbp::BackendRequest r;
    r.backend = name;
    r.gl = o.gl;
    try {
      b.gl[name] = kcbp::make_support_search(r);
      std::printf("# %s\n", b.gl[name]->name().c_str());
    } catch (const kcbp::BackendError& e) {
      std::printf("# %s unavailable: %s\n", name, e.what());
    }
  }
  return b;
}

std::string cell(double ms) {
  char buf[32];
  if (ms < 0) return "-";
  std::snprintf(buf, sizeof buf, ms < 10 ? "%.2f" : "%.1f", ms);
  return buf;
}

void table_2_1(const Backends& b, const Options& o, const std::string& model, const std::vector<glm::dvec3>& points, bool big) {
  std::printf("\n## Table 2.1: %s (%zu points), ms per search; speedup = cpu-ref / min(GL)\n", model.c_str(), points.size());
  std::printf("%5s %9s %9s %9s %9s %9s %9s %9s %8s\n", "k", "cpu-ref", "cpu-fast", "zbuffer", "pingpong", "compute", "ref/GL",
              "fast/GL", "exact");
  for (size_t k : kThesisK) {
    if (big && !o.full && k != 6 && k != 26 && k != 106 && k != 206) continue;
    const auto normals = random_normals(k, 100 + static_cast<uint32_t>(k));
    SupportProblem p;
    p.points = points.data(), p.num_points = points.size(), p.normals = normals.data(), p.num_normals = k;
    SupportResult want;
    b.reference->search(p, want);
    bool ok = true;
    const double ref = time_search(*b.reference, p, big ? 1 : o.reps, nullptr, nullptr);
    const double fast = time_search(*b.fast, p, o.reps, &want, &ok);
    double gl[3] = {-1, -1, -1};
    const char* names[3] = {"gl-zbuffer", "gl-pingpong", "gl-compute"};
    double best = 1e300;
    for (int i = 0; i < 3; ++i) {
      auto it = b.gl.find(names[i]);
      if (it == b.gl.end()) continue;
      if (i == 0 && big && !o.full && k > 26) continue;  // the depth search draws n x k points: seconds on llvmpipe
      gl[i] = time_search(*it->second, p, o.reps, &want, &ok);
      best = std::min(best, gl[i]);
    }
    std::printf("%5zu %9s %9s %9s %9s %9s %9.2f %9.2f %8s\n", k, cell(ref).c_str(), cell(fast).c_str(), cell(gl[0]).c_str(),
                cell(gl[1]).c_str(), cell(gl[2]).c_str(), best < 1e300 ? ref / best : 0.0, best < 1e300 ? fast / best : 0.0,
                ok ? "yes" : "NO");
    std::fflush(stdout);
  }
}

void table_2_2(const Backends& b, const Options& o, const std::vector<std::pair<std::string, std::vector<glm::dvec3>>>& models) {
  const std::vector<size_t> ks = o.full ? std::vector<size_t>{6, 16, 26, 36, 46, 56, 66, 76, 86, 106, 136} : std::vector<size_t>{6, 26, 106};
  std::printf("\n## Table 2.2: vectorised CPU (cpu-fast) against the best of gl-pingpong / gl-compute, ms; ratio = cpu-fast / GL\n");
  std::printf("%-28s %9s", "model", "points");
  for (size_t k : ks) std::printf("  k=%-3zu fast / GL  ratio", k);
  std::printf("\n");
  for (const auto& [name, points] : models) {
    std::printf("%-28s %9zu", name.c_str(), points.size());
    for (size_t k : ks) {
      const auto normals = random_normals(k, 200 + static_cast<uint32_t>(k));
      SupportProblem p;
      p.points = points.data(), p.num_points = points.size(), p.normals = normals.data(), p.num_normals = k;
      const double fast = time_search(*b.fast, p, o.reps, nullptr, nullptr);
      double best = -1;
      for (const char* gl : {"gl-pingpong", "gl-compute"}) {
        auto it = b.gl.find(gl);
        if (it == b.gl.end()) continue;
        const double t = time_search(*it->second, p, o.reps, nullptr, nullptr);
        if (best < 0 || t < best) best = t;
      }
      std::printf("  %8s / %-7s %5.2f", cell(fast).c_str(), cell(best).c_str(), best > 0 ? fast / best : 0.0);
    }
    std::printf("\n");
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--full") o.full = true;
    else if (a == "--gl") o.gl = value();
    else if (a == "--reps") o.reps = std::max(1, std::atoi(value().c_str()));
    else if (a == "--meshes") o.meshes = value();
    else {
      std::fprintf(stderr, "usage: kcbp_bench_gl [--full] [--gl auto|egl|egl-device|egl-surfaceless|osmesa] [--reps N] [--meshes DIR]\n");
      return 2;
    }
  }
  try {
    const Backends b = make_backends(o);
    // Meshes: the classic set when present (sorted by name); the 1M cloud always.
    std::vector<std::pair<std::string, std::vector<glm::dvec3>>> models;
    std::error_code ec;
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(o.meshes, ec))
      if (e.path().extension() == ".obj") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (files.empty()) std::printf("# no meshes in %s: tables use the 1M cloud only\n", o.meshes.c_str());
    for (const auto& f : files) models.emplace_back(f.stem().string(), kcbp::read_mesh(f.string()).vertices);
    std::vector<glm::dvec3> million = cloud(1010815, 7);

    auto small = std::find_if(models.begin(), models.end(), [](const auto& m) { return m.first == "cheese_8kv"; });
    if (small != models.end()) table_2_1(b, o, small->first, small->second, false);
    table_2_1(b, o, "cloud_1M (Bugatti-sized)", million, true);
    models.emplace_back("cloud_1M", std::move(million));
    table_2_2(b, o, models);
    if (auto it = b.gl.find("gl-compute"); it != b.gl.end()) {
      const kcbp::GlSearchStats* s = kcbp::gl_search_stats(*it->second);
      std::printf("\n# last gl-compute search: %zu cells, %zu decided on the GPU, %zu rescanned; pack %.1f ms, gpu %.1f ms, resolve %.1f ms\n",
                  s->cells, s->certain, s->rescanned, s->pack_ms, s->gpu_ms, s->resolve_ms);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kcbp_bench_gl: %s\n", e.what());
    return 1;
  }
  return 0;
}
