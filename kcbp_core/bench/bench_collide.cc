// kcbp_bench_collide [OUT_DIR] [POSES]: collision query costs on a 5k-triangle icosphere against a
// 5k-triangle torus and on shipped concave pairs, for k = 14, 26, 44 and each node test, and for
// an OBB tree on the same topology and leaves (obb_tree.h: the node volume compared alone).
// Writes OUT_DIR/<case>_{a,b}.obj, <case>_poses.txt and results.json so that
// kcbp_core/bench/fcl_compare.py runs FCL on the very same meshes and poses and prints ratios.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "../tests/shapes.h"
#include "../tools/pose_file.h"
#include "kcbp/bvh.h"
#include "kcbp/collide.h"
#include "kcbp/gjk.h"
#include "obb_tree.h"

namespace {

using namespace kcbp;
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

struct Case {
  std::string name;
  TriMesh a, b;
};

// Random poses (B in A's frame) for which the meshes intersect, by the query itself; each pose
// is written as x y z qw qx qy qz.
std::vector<std::array<double, 7>> overlapping_poses(const MeshBvh& a, const MeshBvh& b, int n, double spread, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(-spread, spread);
  std::vector<std::array<double, 7>> out;
  CollideOptions o;
  o.boolean_only = true;
  CollideResult r;
  for (int tries = 0; static_cast<int>(out.size()) < n && tries < 200 * n; ++tries) {
    std::array<double, 7> p{u(rng), u(rng), u(rng), g(rng), g(rng), g(rng), g(rng)};
    const double qn = std::sqrt(p[3] * p[3] + p[4] * p[4] + p[5] * p[5] + p[6] * p[6]);  // > 0 almost surely
    for (int i = 3; i < 7; ++i) p[i] /= qn;
    Pose pose;
    pose.translation = {p[0], p[1], p[2]};
    pose.rotation = cli::quat_to_matrix(p[3], p[4], p[5], p[6]);
    collide(a, Pose{}, b, pose, o, r);
    if (r.intersect) out.push_back(p);
  }
  return out;
}

Pose to_pose(const std::array<double, 7>& p);

// Poses of resting contact, what a simulation asks for: a random orientation and direction; B
// moved out along that direction from where the meshes first intersect, by bisection to where
// they just touch, then pushed in by `depth`. Kept where the query then finds an intersection.
std::vector<std::array<double, 7>> shallow_poses(const MeshBvh& a, const MeshBvh& b, int n, double depth, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::vector<std::array<double, 7>> out;
  CollideOptions o;
  o.boolean_only = true;
  CollideResult r;
  const double far = 2.0 * (glm::length(glm::dvec3(a.nodes[0].center)) + a.nodes[0].radius + glm::length(glm::dvec3(b.nodes[0].center)) +
                            b.nodes[0].radius);
  for (int tries = 0; static_cast<int>(out.size()) < n && tries < 50 * n; ++tries) {
    std::array<double, 7> p{0, 0, 0, g(rng), g(rng), g(rng), g(rng)};
    const double qn = std::sqrt(p[3] * p[3] + p[4] * p[4] + p[5] * p[5] + p[6] * p[6]);  // > 0 almost surely
    for (int i = 3; i < 7; ++i) p[i] /= qn;
    glm::dvec3 u(g(rng), g(rng), g(rng));
    u = glm::normalize(u);  // non-zero almost surely
    auto hits = [&](double t) {
      p[0] = u.x * t, p[1] = u.y * t, p[2] = u.z * t;
      collide(a, Pose{}, b, to_pose(p), o, r);
      return r.intersect;
    };
    double lo = -1, hi = far;  // lo intersects, hi does not
    for (int step = 0; step < 64 && lo < 0; ++step)  // the first intersecting offset outward (a ring's hole is empty)
      if (hits(far * step / 64)) lo = far * step / 64;
    if (lo < 0) continue;
    for (int it = 0; it < 50; ++it) {
      const double mid = 0.5 * (lo + hi);
      (hits(mid) ? lo : hi) = mid;
    }
    if (hits(hi - depth)) out.push_back(p);
  }
  return out;
}

Pose to_pose(const std::array<double, 7>& p) {
  Pose pose;
  pose.translation = {p[0], p[1], p[2]};
  pose.rotation = cli::quat_to_matrix(p[3], p[4], p[5], p[6]);
  return pose;
}

struct Run {
  double median_us = 0, node_tests = 0, gjk_calls = 0, tri_tests = 0, contacts = 0;
};

Run run_queries(const MeshBvh& a, const MeshBvh& b, const std::vector<Pose>& poses, const CollideOptions& o) {
  Run r;
  std::vector<double> us;
  CollideResult res;
  for (const Pose& p : poses) {
    const auto t0 = Clock::now();
    collide(a, Pose{}, b, p, o, res);
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    r.node_tests += res.stats.node_tests, r.gjk_calls += res.stats.gjk_calls, r.tri_tests += res.stats.triangle_tests;
    r.contacts += res.contacts.size();
  }
  const double n = std::max<size_t>(poses.size(), 1);
  r.node_tests /= n, r.gjk_calls /= n, r.tri_tests /= n, r.contacts /= n;
  r.median_us = median(us);
  return r;
}

// Node pairs to time one node test on: inner nodes of similar size at relative poses that put
// their centres within the sum of their radii (so some overlap, some do not).
struct NodePairTest {
  uint32_t i, j;
  Pose p;
};

std::vector<NodePairTest> node_pair_tests(const MeshBvh& a, const MeshBvh& b) {
  std::mt19937 rng(7);
  std::vector<uint32_t> ia, ib;
  for (uint32_t i = 0; i < a.nodes.size(); ++i)
    if (!a.nodes[i].leaf()) ia.push_back(i);
  for (uint32_t i = 0; i < b.nodes.size(); ++i)
    if (!b.nodes[i].leaf()) ib.push_back(i);
  std::vector<NodePairTest> tests;
  std::normal_distribution<double> g;
  for (int t = 0; t < 20000; ++t) {
    const uint32_t i = ia[rng() % ia.size()], j = ib[rng() % ib.size()];
    double q[4] = {g(rng), g(rng), g(rng), g(rng)};
    const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    Pose p;
    p.rotation = cli::quat_to_matrix(q[0] / qn, q[1] / qn, q[2] / qn, q[3] / qn);
    const glm::dvec3 dir = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
    const double reach = 0.8 * (a.nodes[i].radius + b.nodes[j].radius);
    p.translation = glm::dvec3(a.nodes[i].center) + dir * reach - p.rotation * glm::dvec3(b.nodes[j].center);
    tests.push_back({i, j, p});
  }
  return tests;
}

// Cost of one GJK node test (BVHs built with inner_vertices) and the share that overlaps.
double gjk_ns(const MeshBvh& a, const MeshBvh& b, const std::vector<NodePairTest>& tests, double* overlap_rate) {
  int overlaps = 0;
  const auto t0 = Clock::now();
  for (const NodePairTest& t : tests) {
    const BvhNode &na = a.nodes[t.i], &nb = b.nodes[t.j];
    PointsSupport sa{&a.node_vertices[na.vert_first], na.vert_count};
    Transformed<PointsSupport> sb{{&b.node_vertices[nb.vert_first], nb.vert_count}, t.p.rotation, t.p.translation};
    GjkInput in;
    in.initial_direction = glm::dvec3(na.center) - (t.p.rotation * glm::dvec3(nb.center) + t.p.translation);
    in.separation = a.cull_slop + b.cull_slop;
    in.tolerance = 1e-3 * in.separation;
    overlaps += gjk(sa, sb, in).status != GjkStatus::kSeparated;
  }
  const double ns = std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / tests.size();
  *overlap_rate = double(overlaps) / tests.size();
  return ns;
}

// The same for one OBB test (15 axes) of the same node pairs' boxes, the float rotation and
// translation made per test, as a query would make them once per pose.
double obb_ns(const bench::ObbTree& a, const bench::ObbTree& b, const std::vector<NodePairTest>& tests, float sep, double* overlap_rate) {
  std::vector<std::pair<glm::mat3, glm::vec3>> frames;
  for (const NodePairTest& t : tests) frames.push_back({glm::mat3(t.p.rotation), glm::vec3(t.p.translation)});
  int overlaps = 0;
  const auto t0 = Clock::now();
  for (size_t n = 0; n < tests.size(); ++n)
    overlaps += obb_overlap(a.boxes[tests[n].i], b.boxes[tests[n].j], frames[n].first, frames[n].second, sep);
  const double ns = std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / tests.size();
  *overlap_rate = double(overlaps) / tests.size();
  return ns;
}

// The OBB tree's query over poses: medians and mean node and triangle tests.
Run run_obb(const MeshBvh& a, const bench::ObbTree& ta, const MeshBvh& b, const bench::ObbTree& tb, const std::vector<Pose>& poses,
            bool first_hit) {
  Run r;
  std::vector<double> us;
  bench::ObbQueryResult res;
  for (const Pose& p : poses) {
    const auto t0 = Clock::now();
    bench::obb_collide(a, ta, b, tb, p, first_hit, res);
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    r.node_tests += res.node_tests, r.tri_tests += res.triangle_tests, r.contacts += res.pairs.size();
  }
  const double n = std::max<size_t>(poses.size(), 1);
  r.node_tests /= n, r.tri_tests /= n, r.contacts /= n;
  r.median_us = median(us);
  return r;
}

TriMesh load(const std::string& name) {
  const char* dir = std::getenv("KCBP_MODELS");
  return read_mesh(std::string(dir ? dir : "models") + "/meshes/" + name);
}

double spread_of(const TriMesh& m) {
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (const auto& v : m.vertices) lo = glm::min(lo, v), hi = glm::max(hi, v);
  return 0.3 * glm::length(hi - lo);
}

}  // namespace

int main(int argc, char** argv) {
  // Anything that looks like a flag is a mistake here (an OUT_DIR called "--help" was created once).
  if (argc > 3 || (argc > 1 && argv[1][0] == '-')) {
    std::fprintf(stderr, "usage: kcbp_bench_collide [OUT_DIR] [POSES]   (defaults: out/bench_collide 1000)\n");
    return argc > 1 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") ? 0 : 2;
  }
  const std::string out_dir = argc > 1 ? argv[1] : "out/bench_collide";
  const int n_poses = argc > 2 ? std::atoi(argv[2]) : 1000;
  if (n_poses < 1) {
    std::fprintf(stderr, "kcbp_bench_collide: POSES must be a positive integer, got '%s'\n", argv[2]);
    return 2;
  }
  std::filesystem::create_directories(out_dir);
  std::vector<Case> cases;
  cases.push_back({"icosphere_torus", test::icosphere(4, 0.5), test::torus(1.0, 0.3, 50, 50)});
  try {
    cases.push_back({"hole_peg", load("factory_round_hole_8mm.obj"), load("factory_round_peg_8mm.obj")});
    cases.push_back({"nut_bolt", load("factory_nut_m16.obj"), load("factory_bolt_m16.obj")});
    cases.push_back({"bowl_cup", load("bowl.stl"), load("cup.stl")});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skipping shipped pairs: %s\n", e.what());
  }
  std::ofstream json(out_dir + "/results.json");
  json << "{\"cases\": [\n";
  std::printf("%-16s %4s %6s %9s %6s %10s | %10s %8s %7s %7s | %10s %8s %8s | %8s %7s\n", "case", "k", "tris", "build_ms", "B/node",
              "verts/node", "bool_us", "nodes", "gjk", "tris", "full4_us", "nodes", "tris", "gjk_ns", "ovl");
  bool first_json = true;
  for (const Case& c : cases) {
    std::vector<std::array<double, 7>> raw, shallow_raw;
    std::vector<Pose> poses, shallow;
    for (int k : {14, 26, 44}) {
      MeshBvhOptions bo;
      bo.k = k;
      const auto a = build_mesh_bvh(c.a, bo), b = build_mesh_bvh(c.b, bo);
      if (raw.empty()) {
        raw = overlapping_poses(*a, *b, n_poses, spread_of(c.a), 11);
        for (const auto& p : raw) poses.push_back(to_pose(p));
        std::ofstream pf(out_dir + "/" + c.name + "_poses.txt");
        pf.precision(17);
        for (const auto& p : raw) pf << p[0] << ' ' << p[1] << ' ' << p[2] << ' ' << p[3] << ' ' << p[4] << ' ' << p[5] << ' ' << p[6] << '\n';
        std::vector<std::vector<uint32_t>> fa, fb;
        for (const auto& t : c.a.triangles) fa.push_back({t[0], t[1], t[2]});
        for (const auto& t : c.b.triangles) fb.push_back({t[0], t[1], t[2]});
        write_obj(out_dir + "/" + c.name + "_a.obj", c.a.vertices, fa);
        write_obj(out_dir + "/" + c.name + "_b.obj", c.b.vertices, fb);
      }
      CollideOptions ob;
      ob.boolean_only = true;
      CollideOptions of;
      of.max_contacts = 4;
      // Warm up caches once, then measure.
      run_queries(*a, *b, poses, ob);
      const Run rb = run_queries(*a, *b, poses, ob), rf = run_queries(*a, *b, poses, of);
      // Resting contact: the same full query on shallow poses, cold and then from a candidate
      // cache made at the pose a moment before (B moved by a millionth of A's size since): the
      // first query from the new list, and the median of the next nine as B keeps jittering by
      // that much (a resting body's steps).
      if (shallow_raw.empty()) {
        shallow_raw = shallow_poses(*a, *b, n_poses / 4, 1e-3 * a->length_scale, 13);
        for (const auto& p : shallow_raw) shallow.push_back(to_pose(p));
        std::ofstream pf(out_dir + "/" + c.name + "_shallow_poses.txt");
        pf.precision(17);
        for (const auto& p : shallow_raw) pf << p[0] << ' ' << p[1] << ' ' << p[2] << ' ' << p[3] << ' ' << p[4] << ' ' << p[5] << ' ' << p[6] << '\n';
      }
      const Run rs = run_queries(*a, *b, shallow, of);
      std::vector<double> cached_us, steady_us;
      for (const Pose& p : shallow) {
        CandidateCache cache;
        CollideResult res;
        Pose before = p;
        before.translation -= glm::dvec3(1e-6 * a->length_scale);
        collide(*a, Pose{}, *b, before, of, res, &cache);
        for (int step = 0; step < 10; ++step) {
          Pose now = p;
          now.translation += glm::dvec3(step % 2 ? 1e-6 * a->length_scale : 0.0);
          const auto t0 = Clock::now();
          collide(*a, Pose{}, *b, now, of, res, &cache);
          (step == 0 ? cached_us : steady_us).push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
        }
      }
      const double cached_median = median(cached_us), steady_median = median(steady_us);
      // GJK on inner nodes too: needs the clipped inner-node vertices.
      MeshBvhOptions bi = bo;
      bi.inner_vertices = true;
      const auto ai = build_mesh_bvh(c.a, bi), bbi = build_mesh_bvh(c.b, bi);
      double ovl = 0;
      const std::vector<NodePairTest> node_pairs = node_pair_tests(*ai, *bbi);
      const double gns = gjk_ns(*ai, *bbi, node_pairs, &ovl);
      const Run ib = run_queries(*ai, *bbi, poses, ob), iff = run_queries(*ai, *bbi, poses, of);
      const double inner_build_ms = bvh_stats(*ai).build_ms + bvh_stats(*bbi).build_ms;
      const BvhStats sa = bvh_stats(*a), sb = bvh_stats(*b);
      const double build_ms = sa.build_ms + sb.build_ms;
      std::printf("%-16s %4d %6zu %9.2f %6.0f %10.1f | %10.2f %8.1f %7.1f %7.1f | %10.2f %8.1f %8.1f | %8.0f %7.2f\n", c.name.c_str(), k,
                  c.a.triangles.size() + c.b.triangles.size(), build_ms, (sa.bytes_per_node * sa.nodes + sb.bytes_per_node * sb.nodes) / (sa.nodes + sb.nodes),
                  (sa.mean_node_vertices * sa.nodes + sb.mean_node_vertices * sb.nodes) / (sa.nodes + sb.nodes), rb.median_us,
                  rb.node_tests, rb.gjk_calls, rb.tri_tests, rf.median_us, rf.node_tests, rf.tri_tests, gns, ovl);
      std::printf("%-16s %4s %6s %9.2f %6.0f %10.1f | %10.2f %8.1f %7.1f %7.1f | %10.2f %8.1f %8.1f |   (GJK on inner nodes too)\n", "", "", "",
                  inner_build_ms, bvh_stats(*ai).bytes_per_node, bvh_stats(*ai).mean_node_vertices, ib.median_us, ib.node_tests, ib.gjk_calls,
                  ib.tri_tests, iff.median_us, iff.node_tests, iff.tri_tests);
      std::printf("%-16s %4s %6s %9s %6s %10s | %10s %8s %7s %7s | %10.2f %8.1f %8.1f |   (%zu resting poses, 1e-3 deep; from a candidate cache: %.2f us first, %.2f us after)\n", "", "", "", "", "", "",
                  "", "", "", "", rs.median_us, rs.node_tests, rs.tri_tests, shallow.size(), cached_median, steady_median);
      // Node-test variants at k = 26 (the cascade's levels).
      std::string obb_json;
      if (k == 26) {
        for (auto [nt, label] : {std::pair{NodeTest::kSphere, "sphere"}, std::pair{NodeTest::kSlabs, "slabs"}}) {
          CollideOptions v = of;
          v.node_test = nt;
          CollideOptions vb = ob;
          vb.node_test = nt;
          const Run xb = run_queries(*a, *b, poses, vb), xf = run_queries(*a, *b, poses, v);
          std::printf("%-16s %4s %6s %9s %6s %10s | %10.2f %8.1f %7s %7.1f | %10.2f %8.1f %8.1f |   (node test: %s only)\n", "", "", "", "", "", "",
                      xb.median_us, xb.node_tests, "-", xb.tri_tests, xf.median_us, xf.node_tests, xf.tri_tests, label);
        }
        // An OBB tree on the same topology and leaves: node volumes compared alone. Its full
        // column lists all intersecting pairs and makes no contacts (kcbp's makes 4 from them).
        const auto f0 = Clock::now();
        const bench::ObbTree oa = bench::build_obb_tree(*a), obt = bench::build_obb_tree(*b);
        const double obb_fit_ms = std::chrono::duration<double, std::milli>(Clock::now() - f0).count();
        run_obb(*a, oa, *b, obt, poses, true);  // warm up
        const Run ob1 = run_obb(*a, oa, *b, obt, poses, true), oball = run_obb(*a, oa, *b, obt, poses, false);
        const Run obs = run_obb(*a, oa, *b, obt, shallow, false);
        double obb_ovl = 0;
        const bench::ObbTree oai = bench::build_obb_tree(*ai), obi = bench::build_obb_tree(*bbi);
        const double ons = obb_ns(oai, obi, node_pairs, float(ai->cull_slop + bbi->cull_slop), &obb_ovl);
        const double obb_bytes = sizeof(BvhNode) + sizeof(Obb);  // its node: the BVH's links and leaf range, and the box
        std::printf("%-16s %4s %6s %9.2f %6.0f %10s | %10.2f %8.1f %7s %7.1f | %10.2f %8.1f %8.1f | %8.1f %7.2f   (OBB tree, same topology; all pairs, no contacts; fit only in build)\n",
                    "", "", "", obb_fit_ms, obb_bytes, "", ob1.median_us, ob1.node_tests, "-", ob1.tri_tests, oball.median_us, oball.node_tests,
                    oball.tri_tests, ons, obb_ovl);
        std::printf("%-16s %4s %6s %9s %6s %10s | %10s %8s %7s %7s | %10.2f %8.1f %8.1f |   (OBB tree on the resting poses, all pairs)\n", "", "", "", "", "", "",
                    "", "", "", "", obs.median_us, obs.node_tests, obs.tri_tests);
        obb_json = ", \"obb\": {\"fit_ms\": " + std::to_string(obb_fit_ms) + ", \"bool_us\": " + std::to_string(ob1.median_us) +
                   ", \"all_us\": " + std::to_string(oball.median_us) + ", \"shallow_all_us\": " + std::to_string(obs.median_us) +
                   ", \"node_tests_bool\": " + std::to_string(ob1.node_tests) + ", \"node_tests_all\": " + std::to_string(oball.node_tests) +
                   ", \"tri_tests_all\": " + std::to_string(oball.tri_tests) + ", \"node_tests_shallow\": " + std::to_string(obs.node_tests) +
                   ", \"obb_ns\": " + std::to_string(ons) + "}";
      }
      json << (first_json ? "" : ",\n") << "  {\"case\": \"" << c.name << "\", \"k\": " << k << ", \"poses\": " << poses.size()
           << ", \"build_ms\": " << build_ms << ", \"build_a_ms\": " << sa.build_ms << ", \"build_b_ms\": " << sb.build_ms
           << ", \"bool_us\": " << rb.median_us << ", \"full4_us\": " << rf.median_us << ", \"node_tests_bool\": " << rb.node_tests
           << ", \"node_tests_full\": " << rf.node_tests << ", \"gjk_ns\": " << gns << ", \"inner_gjk_build_ms\": " << inner_build_ms << ", \"inner_gjk_bool_us\": " << ib.median_us
           << ", \"inner_gjk_full4_us\": " << iff.median_us << ", \"bytes_per_node\": " << sa.bytes_per_node
           << ", \"shallow_full4_us\": " << rs.median_us << ", \"shallow_cached_us\": " << cached_median << ", \"shallow_steady_us\": " << steady_median
           << ", \"tri_tests_full\": " << rf.tri_tests << ", \"node_tests_shallow\": " << rs.node_tests << obb_json << "}";
      first_json = false;
    }
  }
  json << "\n]}\n";
  std::printf("\nwrote %s/results.json; run: .venv/bin/python kcbp_core/bench/fcl_compare.py %s\n", out_dir.c_str(), out_dir.c_str());
  return 0;
}
