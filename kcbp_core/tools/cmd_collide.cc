// kcbp collide: contacts between two meshes, B at each pose of a file (A at the identity).
#include <chrono>
#include <cstdio>
#include <string>

#include "args.h"
#include "commands.h"
#include "exit_codes.h"
#include "json_writer.h"
#include "kcbp/bvh.h"
#include "kcbp/collide.h"
#include "kcbp/error.h"
#include "kcbp/mesh_io.h"
#include "kcbp/mesh_limits.h"
#include "pose_file.h"

namespace kcbp::cli {
namespace {

const char* kUsage =
    "usage: kcbp collide MESH_A MESH_B --poses FILE [--margin M] [--max-contacts N] [-k K]\n"
    "                    [--leaf L] [--equal-area] [--boolean] [--pairs] [--trajectory] [--json]\n"
    "  MESH_A, MESH_B    .obj .stl .ply .off meshes\n"
    "  --poses FILE      one pose of B in A's frame per line: x y z qw qx qy qz\n"
    "  --margin M        also report contacts up to distance M (default 0)\n"
    "  --max-contacts N  contacts after reduction, >= 1 (default 4, MuJoCo's mesh-mesh cap)\n"
    "  -k K              planes per node volume, 4..1024 (default 26)\n"
    "  --leaf L          triangles per BVH leaf, 1..32 (default 8)\n"
    "  --equal-area      equal-area node normals instead of each mesh's own k-CBP normals\n"
    "  --boolean         stop at the first intersecting triangle pair (no contacts)\n"
    "  --pairs           also list the intersecting triangle index pairs\n"
    "  --trajectory      the poses are consecutive steps of one motion: keep a candidate cache\n"
    "                    across them (temporal coherence; the same answers, faster at rest)\n"
    "  --json            one JSON object per pose per line:\n"
    "                    {\"intersect\": b, \"contacts\": [{\"pos\": [..], \"normal\": [..], \"dist\": d}], \"pairs\": [[ta, tb]], \"time_us\": t}\n";

struct Request {
  std::string a, b, poses;
  MeshBvhOptions bvh;
  CollideOptions collide;
  bool json = false;
  bool trajectory = false;
};

Request parse(int argc, char** argv) {
  Args a(argc, argv);
  Request r;
  std::vector<std::string> files;
  while (!a.done()) {
    const std::string s = a.next();
    if (s == "--poses") r.poses = a.value(s);
    else if (s == "--margin") r.collide.margin = a.real(s, 0, 1e300);
    else if (s == "--max-contacts") r.collide.max_contacts = static_cast<int>(a.integer(s, 1, 1 << 20));
    else if (s == "-k") r.bvh.k = static_cast<int>(a.integer(s, 4, 1024));
    else if (s == "--leaf") r.bvh.leaf = static_cast<int>(a.integer(s, 1, 32));
    else if (s == "--equal-area") r.bvh.normals = NodeNormals::kEqualArea;
    else if (s == "--boolean") r.collide.boolean_only = true;
    else if (s == "--pairs") r.collide.want_pairs = true;
    else if (s == "--json") r.json = true;
    else if (s == "--trajectory") r.trajectory = true;
    else if (!s.empty() && s[0] == '-') throw InputError("unknown option '" + s + "'");
    else files.push_back(s);
  }
  if (files.size() != 2) throw InputError("expected two meshes, MESH_A and MESH_B");
  if (r.poses.empty()) throw InputError("--poses FILE is required");
  r.a = files[0], r.b = files[1];
  return r;
}

}  // namespace

int run_collide(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") return std::fputs(kUsage, stdout), 0;
  try {
    const Request r = parse(argc, argv);
    const std::vector<Pose> poses = read_poses(r.poses);
    const TriMesh mesh_a = read_mesh(r.a);
    check_mesh_limits(mesh_a, r.a);
    const auto a = build_mesh_bvh(mesh_a, r.bvh);
    const TriMesh mesh_b = read_mesh(r.b);
    check_mesh_limits(mesh_b, r.b);
    const auto b = build_mesh_bvh(mesh_b, r.bvh);
    if (!r.json) {
      const BvhStats sa = bvh_stats(*a), sb = bvh_stats(*b);
      std::printf("# A %s: %zu triangles, %d nodes, depth %d, %.0f bytes/node, build %.2f ms\n", r.a.c_str(), a->triangles.size(),
                  sa.nodes, sa.depth, sa.bytes_per_node, sa.build_ms);
      std::printf("# B %s: %zu triangles, %d nodes, depth %d, %.0f bytes/node, build %.2f ms\n", r.b.c_str(), b->triangles.size(),
                  sb.nodes, sb.depth, sb.bytes_per_node, sb.build_ms);
    }
    int errors = 0;
    CollideResult res;
    CandidateCache cache;
    const Pose identity;
    for (size_t i = 0; i < poses.size(); ++i) {
      std::string error;
      const auto t0 = std::chrono::steady_clock::now();
      try {
        collide(*a, identity, *b, poses[i], r.collide, res, r.trajectory ? &cache : nullptr);
      } catch (const InputError& e) {
        error = e.what(), ++errors;
        res = CollideResult{};
      }
      const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
      if (r.json) {
        JsonWriter j;
        j.begin_object().key("intersect").value(res.intersect).key("contacts").begin_array();
        for (const Contact& c : res.contacts)
          j.begin_object().key("pos").value(c.pos).key("normal").value(c.normal).key("dist").value(c.dist).end_object();
        j.end_array();
        if (r.collide.want_pairs) {
          j.key("pairs").begin_array();
          for (const auto& p : res.pairs) j.begin_array().value(p.first).value(p.second).end_array();
          j.end_array();
        }
        j.key("time_us").value(us);
        j.key("node_tests").value(res.stats.node_tests).key("triangle_tests").value(res.stats.triangle_tests);
        if (!error.empty()) j.key("error").value(error);
        j.end_object();
        std::printf("%s\n", j.str().c_str());
      } else {
        std::printf("pose %zu: %s, %zu contacts, %.1f us, %d node tests, %d triangle tests%s%s\n", i,
                    res.intersect ? "intersect" : "apart", res.contacts.size(), us, res.stats.node_tests,
                    res.stats.triangle_tests, error.empty() ? "" : ", error: ", error.c_str());
        for (const Contact& c : res.contacts)
          std::printf("  pos %.9g %.9g %.9g  normal %.6f %.6f %.6f  dist %.9g\n", c.pos.x, c.pos.y, c.pos.z, c.normal.x,
                      c.normal.y, c.normal.z, c.dist);
        if (r.collide.want_pairs)
          for (const auto& p : res.pairs) std::printf("  pair %d %d\n", p.first, p.second);
      }
    }
    return errors ? 2 : 0;
  } catch (const std::exception&) {
    return report_current_exception("collide");
  }
}

}  // namespace kcbp::cli
