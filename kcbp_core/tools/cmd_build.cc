// kcbp build: a k-CBP (or k-DOP / equal-area baseline) of a mesh or point file, with its
// tightness against CGAL's exact hull and the time of every stage.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "args.h"
#include "commands.h"
#include "exit_codes.h"
#include "json_writer.h"
#include "kcbp/build.h"
#include "kcbp/error.h"
#include "kcbp/hull.h"
#include "kcbp/mesh_io.h"
#ifdef KCBP_HAVE_GL
#include "kcbp/backends.h"
#endif

namespace kcbp::cli {
namespace {

const char* kUsage =
    "usage: kcbp build MESH [-k K] [-a A] [--grid XI] [--refine N] [--kdop K | --equal-area]\n"
    "                  [--backend auto|cpu|cpu-reference|gl-zbuffer|gl-pingpong|gl-compute] [--gl auto|egl|osmesa]\n"
    "                  [--out FILE.obj] [--json] [--no-hull]\n"
    "  MESH            .obj .stl .ply .off mesh, or .xyz points\n"
    "  -k K            planes, 4..1024 (default 26)\n"
    "  -a A            largest approximate-hull faces kept as normals (default min(6, k/4))\n"
    "  --grid XI       approximate-hull grid cells per side (default 10)\n"
    "  --refine N      volume-descent steps on the normals (default 40; 0 = the thesis's method)\n"
    "  --kdop K        the fixed-direction k-DOP baseline instead (K = 6, 14, 18, 26)\n"
    "  --equal-area    the unclustered equal-area normals instead\n"
    "  --out FILE.obj  write the polytope\n"
    "  --json          one JSON object on stdout\n"
    "  --no-hull       skip CGAL's exact hull (no tightness)\n";

struct Request {
  std::string mesh, out, backend = "cpu", gl = "auto";
  BuildOptions options;
  int kdop = 0;
  bool equal_area = false, json = false, hull = true;
};

Request parse(int argc, char** argv) {
  Args a(argc, argv);
  Request r;
  while (!a.done()) {
    const std::string s = a.next();
    if (s == "-k") r.options.k = static_cast<int>(a.integer(s, 4, 1024));
    else if (s == "-a") r.options.keep = static_cast<int>(a.integer(s, 0, 1024));
    else if (s == "--grid") r.options.grid = static_cast<int>(a.integer(s, 1, 1000));
    else if (s == "--refine") r.options.refine_iterations = static_cast<int>(a.integer(s, 0, 100000));
    else if (s == "--kdop") r.kdop = static_cast<int>(a.integer(s, 6, 26));
    else if (s == "--equal-area") r.equal_area = true;
    else if (s == "--backend") r.backend = a.value(s);
    else if (s == "--gl") r.gl = a.value(s);
    else if (s == "--out") r.out = a.value(s);
    else if (s == "--json") r.json = true;
    else if (s == "--no-hull") r.hull = false;
    else if (!s.empty() && s[0] == '-') throw InputError("unknown option '" + s + "'");
    else if (r.mesh.empty()) r.mesh = s;
    else throw InputError("more than one mesh given ('" + r.mesh + "' and '" + s + "')");
  }
  if (r.mesh.empty()) throw InputError("no mesh given");
  if (r.options.keep > r.options.k)
    throw InputError("option -a must not exceed k: got a=" + std::to_string(r.options.keep) + " with k=" + std::to_string(r.options.k));
  return r;
}

std::unique_ptr<SupportSearch> make_search(const Request& r, size_t work, std::string* log) {
#ifdef KCBP_HAVE_GL
  BackendRequest b;
  b.backend = r.backend;
  b.gl = r.gl;
  b.work_hint = work;
  try {
    return make_support_search(b, log);
  } catch (const InputError& e) {
    throw InputError(std::string("option --backend: ") + e.what());
  }
#else
  if (r.backend == "cpu" || r.backend == "auto") return make_cpu_fast_search();
  if (r.backend == "cpu-reference") return make_cpu_reference_search();
  throw InputError("option --backend: '" + r.backend + "' is not available in this build (valid: auto, cpu, cpu-reference)");
#endif
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int run_build(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") return std::fputs(kUsage, stdout), 0;
  try {
    const Request r = parse(argc, argv);
    const TriMesh mesh = read_mesh(r.mesh);
    std::string log;
    const auto search = make_search(r, mesh.vertices.size() * static_cast<size_t>(r.options.k), &log);
    if (!log.empty()) std::fprintf(stderr, "kcbp: %s\n", log.c_str());
    BuildOptions options = r.options;
    options.search = search.get();
    BuildResult built = r.kdop ? build_kdop(mesh.vertices, r.kdop, r.mesh, search.get())
                        : r.equal_area ? build_equal_area(mesh.vertices, options.k, r.mesh, search.get())
                                       : build_kcbp(mesh.vertices, options, r.mesh);
    const Polytope& p = built.polytope;
    double hull_volume = 0, hull_ms = 0;
    size_t hull_faces = 0;
    if (r.hull) {
      const auto t0 = std::chrono::steady_clock::now();
      const ConvexHull hull = exact_hull(mesh.vertices, r.mesh.c_str());
      hull_ms = ms_since(t0);
      hull_volume = hull.volume;
      hull_faces = hull.merged_faces().size();
    }
    const double tau = r.hull && p.volume > 0 ? hull_volume / p.volume : 0.0;
    std::vector<std::vector<uint32_t>> faces;
    for (const auto& f : p.faces) faces.push_back(f.vertices);
    if (!r.out.empty()) write_obj(r.out, p.vertices, faces);
    const BuildTimings& t = built.timings;
    const std::string kind = r.kdop ? std::to_string(r.kdop) + "-DOP" : r.equal_area ? "equal-area" : "k-CBP";
    if (r.json) {
      JsonWriter j;
      j.begin_object();
      j.key("kind").value(kind).key("k").value(p.k());
      j.key("normals").begin_array();
      for (const auto& n : p.normals) j.value(n);
      j.end_array();
      j.key("offsets").array(p.offsets).key("support_index").array(p.support_index);
      j.key("vertices").begin_array();
      for (const auto& v : p.vertices) j.value(v);
      j.end_array();
      j.key("faces").begin_array();
      for (const auto& f : faces) j.array(f);
      j.end_array();
      j.key("redundant_planes").array(p.redundant_planes);
      j.key("volume").value(p.volume);
      j.key("hull_volume").value(r.hull ? hull_volume : NAN).key("hull_faces").value(static_cast<long long>(hull_faces));
      j.key("tightness").value(r.hull ? tau : NAN);
      j.key("timings_ms").begin_object();
      j.key("approx_hull").value(t.approx_hull_ms).key("kmeans").value(t.kmeans_ms).key("refine").value(t.refine_ms);
      j.key("search").value(t.search_ms).key("intersect").value(t.intersect_ms).key("total").value(t.total_ms());
      j.key("exact_hull").value(hull_ms).end_object();
      j.key("backend").value(search->name());
      j.end_object();
      std::printf("%s\n", j.str().c_str());
    } else {
      std::printf("mesh           %s (%zu vertices, %zu triangles)\n", r.mesh.c_str(), mesh.vertices.size(), mesh.triangles.size());
      std::printf("%-14s k = %d, %zu faces, %zu vertices, %zu redundant planes, volume %.6g\n", kind.c_str(), p.k(), p.faces.size(),
                  p.vertices.size(), p.redundant_planes.size(), p.volume);
      if (r.hull) std::printf("tightness      tau = V(hull) / V(%s) = %.4f (exact hull: %zu faces, volume %.6g)\n", kind.c_str(), tau, hull_faces, hull_volume);
      if (!r.kdop && !r.equal_area) {
        std::printf("approx hull    grid %d, %d faces: %.3f ms\n", r.options.grid, built.approx_hull_faces, t.approx_hull_ms);
        std::printf("k-means        %d iterations%s: %.3f ms\n", built.kmeans.iterations, built.kmeans.converged ? "" : " (cap reached)", t.kmeans_ms);
        std::printf("refine         %d steps at most: %.3f ms\n", r.options.refine_iterations, t.refine_ms);
      }
      std::printf("search         %s: %.3f ms\n", search->name().c_str(), t.search_ms);
      std::printf("intersection   dual mapping: %.3f ms\n", t.intersect_ms);
      std::printf("total          %.3f ms\n", t.total_ms());
      if (r.hull) std::printf("exact hull     CGAL convex_hull_3: %.3f ms\n", hull_ms);
      if (!r.out.empty()) std::printf("wrote          %s\n", r.out.c_str());
    }
    return 0;
  } catch (const std::exception&) {
    return report_current_exception("build");
  }
}

}  // namespace kcbp::cli
