// Step time per scene with kcbp, with MuJoCo's hull collision, with MuJoCo's octree SDF
// (type="sdf") and, where object_sim ships one, with the convex decomposition; and compile time
// with and without kcbp, with MuJoCo's asset cache and kcbp's build cache cold (a first compile)
// and warm (compiling the scene again); compile_ms in the table is kcbp's first build with
// MuJoCo's cache warm. Prints one table and the ratios the issue targets. set_change% is how
// often the contacts between objects (not the floor's) changed from one step to the next after the
// timed steps: a resting scene's should be 0.
// rest_us times the same number of steps again once every scene is at rest (from 5 s on; not with
// --quick), where the first timing may still catch an object rocking into place; carried% is, in as
// many untimed steps after that, the share of kcbp pairs in contact whose contacts persistence
// carried rather than queried.
//
// usage: kcbp_bench_scenes [--steps N] [--quick] [scene.xml ...]
#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "contact_sets.h"
#include "scene_variants.h"

namespace kcbp::sim {
namespace {

struct Timing {
  bool ok = false;
  double compile_ms = 0, step_us = 0;
  int ncon = 0;
  double set_changes = 0;  // percent of steps after the timed ones whose contact set changed
  double rest_us = -1;     // step time once at rest (after kRestAfter seconds), where measured
  double carried = -1;     // at rest, untimed: percent of the pairs in contact that carried their contacts (persistence)
  std::string error;
};

// Seconds of simulated time after which every scene has come to rest (the ball in the torus
// rocks for its first 3 s with the contact memory): the second, "at rest" timing starts there.
constexpr double kRestAfter = 5.0;

// Warm up into contact (the first `settle` seconds), then time `steps` steps; scenes with
// actuators follow their script (ScriptedControls) throughout. With `at_rest`, `steps` more are
// timed from kRestAfter seconds on.
Timing Measure(const std::string& path, Variant variant, bool decomposition, double settle, int steps, bool at_rest = false) {
  Timing t;
  double compile_s = 0;
  ModelPtr m = LoadScene(path, decomposition ? Variant::kKcbp : variant, &t.error, &compile_s);
  if (!m) return t;
  t.compile_ms = 1e3 * compile_s;
  DataPtr d(mj_makeData(m.get()));
  while (d->time < settle) ScriptedControls(m.get(), d.get()), mj_step(m.get(), d.get());
  auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) ScriptedControls(m.get(), d.get()), mj_step(m.get(), d.get());
  t.step_us = 1e6 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / steps;
  t.ncon = d->ncon;
  // Untimed: how often the contact set changes from step to step, over as many steps again.
  ContactPoints before = ObjectContacts(m.get(), d.get());
  int changed = 0;
  for (int i = 0; i < steps; ++i) {
    ScriptedControls(m.get(), d.get()), mj_step(m.get(), d.get());
    ContactPoints now = ObjectContacts(m.get(), d.get());
    changed += ContactSetChanged(before, now);
    before.swap(now);
  }
  t.set_changes = 100.0 * changed / std::max(1, steps);
  if (at_rest) {
    while (d->time < kRestAfter) ScriptedControls(m.get(), d.get()), mj_step(m.get(), d.get());
    const auto rest_start = std::chrono::steady_clock::now();
    for (int i = 0; i < steps; ++i) ScriptedControls(m.get(), d.get()), mj_step(m.get(), d.get());
    t.rest_us = 1e6 * std::chrono::duration<double>(std::chrono::steady_clock::now() - rest_start).count() / steps;
    if (m->nplugin > 0) {
      // Untimed, as many steps again: how much of the at-rest figure is persistence's.
      int carried = 0, in_contact = 0;
      std::vector<mjtNum> before(d->plugin_state, d->plugin_state + m->plugin_statenum[0]);
      for (int i = 0; i < steps; ++i) {
        ScriptedControls(m.get(), d.get()), mj_step(m.get(), d.get());
        const CarriedPairs c = CountCarried(m.get(), before, d.get());
        carried += c.carried, in_contact += c.in_contact;
        before.assign(d->plugin_state, d->plugin_state + m->plugin_statenum[0]);
      }
      t.carried = in_contact > 0 ? 100.0 * carried / in_contact : 0.0;
    }
  }
  t.ok = true;
  return t;
}

// kcbp keeps its most recently released build for a model compiled again at once (the plugin's
// compile-time trial mjData): compiling and freeing another small kcbp model replaces it.
void EvictKcbpBuildCache() {
  std::string error;
  ModelPtr m = LoadXmlString(R"(<mujoco><extension><plugin plugin="kcbp.collision"><instance name="k"/></plugin></extension>
    <asset><mesh name="s" builtin="sphere" params="1"/></asset>
    <worldbody><geom type="mesh" mesh="s"><plugin instance="k"/></geom></worldbody></mujoco>)", &error);
  if (m) DataPtr(mj_makeData(m.get()));
}

// Compile time with both caches emptied first (cold): what a program pays the first time it loads
// the scene (mesh files read, their hulls and BVHs computed); or with both warm: what compiling the
// scene again after another (MuJoCo reuses its meshes and hulls, kcbp its mesh BVHs).
struct CompilePair {
  double kcbp_ms = -1, hull_ms = -1;
};
CompilePair CompileMs(const std::string& path, bool cold) {
  // Medians of nine, kcbp and hull compiles taking turns, so that both see the same load (a single
  // cold compile varied by 20% from run to run here, and by more across a minute). Cold ones with
  // MuJoCo's asset cache emptied and kcbp's build caches holding another model and no mesh.
  std::vector<double> ms[2];
  for (int i = 0; i < 9; ++i) {
    for (int v = 0; v < 2; ++v) {
      EvictKcbpBuildCache();  // warm, too: the scene's meshes come from the mesh cache, not a parked model
      if (cold) ClearKcbpBuildCache(), mj_clearCache(mj_getCache());
      std::string error;
      double compile_s = 0;
      ModelPtr m = LoadScene(path, v == 0 ? Variant::kKcbp : Variant::kHull, &error, &compile_s);
      if (!m) return {};
      ms[v].push_back(1e3 * compile_s);
    }
  }
  for (auto& v : ms) std::sort(v.begin(), v.end());
  return {ms[0][ms[0].size() / 2], ms[1][ms[1].size() / 2]};
}

// printf onto the end of *out.
__attribute__((format(printf, 2, 3))) void Append(std::string* out, const char* format, ...) {
  char line[256];
  va_list args;
  va_start(args, format);
  std::vsnprintf(line, sizeof line, format, args);
  va_end(args);
  *out += line;
}

struct Scene {
  const char* file;
  const char* decomposition;  // nullptr: object_sim ships none
  double settle;              // seconds until the objects are in contact
};

}  // namespace
}  // namespace kcbp::sim

int main(int argc, char** argv) {
  using namespace kcbp::sim;
  int steps = 500;
  bool quick = false;
  std::vector<Scene> scenes = {
      {"ball_torus.xml", nullptr, 0.5},        {"ball_bowl.xml", "ball_bowl_decomposition.xml", 0.5},
      {"mug_peg.xml", "mug_peg_decomposition.xml", 0.5}, {"peg_in_hole.xml", nullptr, 0.3},
      {"bowl_stack.xml", "bowl_stack_decomposition.xml", 0.5}, {"nut_bolt.xml", nullptr, 0.05},
      {"mug_hook.xml", "mug_hook_decomposition.xml", 0.5},
      {"gripper_mug.xml", nullptr, 1.0},  // timed while the closed pads hold the mug
  };
  std::vector<Scene> chosen;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--steps") && i + 1 < argc) steps = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--quick")) quick = true;
    else {
      const size_t before = chosen.size();
      for (const Scene& s : scenes) if (!std::strcmp(s.file, argv[i])) chosen.push_back(s);
      if (chosen.size() == before) {  // a typo would otherwise run all eight scenes
        std::fprintf(stderr, "kcbp_bench_scenes: unknown argument '%s'\nusage: kcbp_bench_scenes [--steps N] [--quick] [scene.xml ...]\nscenes:", argv[i]);
        for (const Scene& s : scenes) std::fprintf(stderr, " %s", s.file);
        std::fprintf(stderr, "\n");
        return std::strcmp(argv[i], "--help") && std::strcmp(argv[i], "-h") ? 2 : 0;
      }
    }
  }
  if (steps < 1) {
    std::fprintf(stderr, "kcbp_bench_scenes: --steps must be a positive integer\n");
    return 2;
  }
  if (!chosen.empty()) scenes = chosen;
  if (quick) steps = std::max(20, steps / 10);
  LoadKcbpPlugin();

  std::printf("%-18s %-14s %11s %11s %6s %12s %11s %9s\n", "scene", "variant", "compile_ms", "step_us", "ncon", "set_change%", "rest_us",
              "carried%");
  std::vector<std::string> ratios;
  for (const Scene& s : scenes) {
    std::string path = ScenePath(s.file);
    // MuJoCo caches mesh assets between compiles: warm that cache with one hull compile first so
    // that both timed compiles see it warm. kcbp's own build cache stays cold for its first
    // compile (the hull variant has no kcbp instance, so it builds nothing).
    Measure(path, Variant::kHull, false, 0.0, 1);
    ClearKcbpBuildCache();  // another scene may have built this one's meshes (the mug's three)
    Timing kcbp = Measure(path, Variant::kKcbp, false, s.settle, steps, !quick);
    Timing queried = Measure(path, Variant::kKcbpQueried, false, s.settle, steps, !quick);
    Timing hull = Measure(path, Variant::kHull, false, s.settle, steps, !quick);
    Timing sdf = Measure(path, Variant::kSdf, false, s.settle, quick ? 5 : std::max(20, steps / 5), !quick);
    Timing dec;
    if (s.decomposition) dec = Measure(ScenePath(s.decomposition), Variant::kKcbp, true, s.settle, steps);
    const CompilePair cold = CompileMs(path, true), again = CompileMs(path, false);
    const double cold_kcbp = cold.kcbp_ms, cold_hull = cold.hull_ms, again_kcbp = again.kcbp_ms, again_hull = again.hull_ms;
    auto row = [&](const char* name, const Timing& t) {
      if (t.ok && t.rest_us >= 0 && t.carried >= 0)
        std::printf("%-18s %-14s %11.1f %11.1f %6d %12.0f %11.1f %9.0f\n", s.file, name, t.compile_ms, t.step_us, t.ncon, t.set_changes,
                    t.rest_us, t.carried);
      else if (t.ok && t.rest_us >= 0)
        std::printf("%-18s %-14s %11.1f %11.1f %6d %12.0f %11.1f %9s\n", s.file, name, t.compile_ms, t.step_us, t.ncon, t.set_changes, t.rest_us, "-");
      else if (t.ok) std::printf("%-18s %-14s %11.1f %11.1f %6d %12.0f %11s\n", s.file, name, t.compile_ms, t.step_us, t.ncon, t.set_changes, "-");
      else std::printf("%-18s %-14s failed: %s\n", s.file, name, t.error.c_str());
    };
    row("kcbp", kcbp);
    row("kcbp_queried", queried);  // persist 0
    row("hull", hull);
    row("sdf", sdf);
    if (s.decomposition) row("decomposition", dec);
    if (kcbp.ok && hull.ok) {
      std::string r;
      Append(&r, "%-18s step kcbp/hull %6.2fx  compile kcbp/hull: cold %5.2fx (%.1f / %.1f ms), again %5.2fx (%.1f / %.1f ms)", s.file,
             kcbp.step_us / hull.step_us, cold_kcbp / cold_hull, cold_kcbp, cold_hull, again_kcbp / again_hull, again_kcbp, again_hull);
      if (sdf.ok) Append(&r, "  step sdf/kcbp %6.1fx  compile sdf/kcbp %5.2fx", sdf.step_us / kcbp.step_us, sdf.compile_ms / kcbp.compile_ms);
      if (dec.ok) Append(&r, "  step decomposition/kcbp %5.2fx", dec.step_us / kcbp.step_us);
      if (kcbp.rest_us > 0 && hull.rest_us > 0) {
        Append(&r, "  at rest: kcbp/hull %6.2fx", kcbp.rest_us / hull.rest_us);
        if (sdf.ok && sdf.rest_us > 0) Append(&r, " sdf/kcbp %6.1fx", sdf.rest_us / kcbp.rest_us);
      }
      if (queried.ok) {
        // Every step queried (no persistence): the exact path's own figures.
        Append(&r, "  persist=0: kcbp/hull %6.2fx", queried.step_us / hull.step_us);
        if (queried.rest_us > 0 && hull.rest_us > 0) Append(&r, " at rest %6.2fx", queried.rest_us / hull.rest_us);
      }
      ratios.push_back(r);
    }
    std::fflush(stdout);
  }
  std::printf("\nratios (targets: step kcbp/hull <= 3, sdf/kcbp >= 10, compile kcbp/hull <= 1.5)\n");
  for (const auto& r : ratios) std::printf("%s\n", r.c_str());
  return 0;
}
