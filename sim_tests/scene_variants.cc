#include "scene_variants.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <sstream>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace kcbp::sim {
namespace {

struct SpecDeleter { void operator()(mjSpec* s) const { mj_deleteSpec(s); } };
using SpecPtr = std::unique_ptr<mjSpec, SpecDeleter>;

bool IsKcbpInstance(mjsElement* plugin_element) {
  mjsPlugin* p = mjs_asPlugin(plugin_element);
  return p && p->plugin_name && std::strcmp(mjs_getString(p->plugin_name), "kcbp.collision") == 0;
}

// Removes kcbp from the spec; with to_sdf, its mesh geoms become MuJoCo SDF geoms.
void StripKcbp(mjSpec* spec, bool to_sdf) {
  std::vector<std::string> kcbp_instances;
  for (mjsElement* e = mjs_firstElement(spec, mjOBJ_PLUGIN); e; e = mjs_nextElement(spec, e)) {
    if (IsKcbpInstance(e)) kcbp_instances.push_back(mjs_getString(mjs_getName(e)));
  }
  for (mjsElement* e = mjs_firstElement(spec, mjOBJ_GEOM); e; e = mjs_nextElement(spec, e)) {
    mjsGeom* g = mjs_asGeom(e);
    if (!g->plugin.active) continue;
    std::string name = g->plugin.name ? mjs_getString(g->plugin.name) : "";
    bool ours = false;
    for (const auto& n : kcbp_instances) ours = ours || n == name;
    if (!ours) continue;
    g->plugin.active = 0;
    mjs_setString(g->plugin.name, "");
    if (to_sdf && g->type == mjGEOM_MESH) g->type = mjGEOM_SDF;
  }
  std::vector<mjsElement*> doomed;
  for (mjsElement* e = mjs_firstElement(spec, mjOBJ_PLUGIN); e; e = mjs_nextElement(spec, e)) {
    if (IsKcbpInstance(e)) doomed.push_back(e);
  }
  for (mjsElement* e : doomed) mjs_delete(spec, e);
}

ModelPtr Compile(mjSpec* spec, std::string* error, double* compile_seconds) {
  auto start = std::chrono::steady_clock::now();
  mjModel* m = mj_compile(spec, nullptr);
  if (compile_seconds) {
    *compile_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  if (!m && error) *error = mjs_getError(spec);
  return ModelPtr(m);
}

}  // namespace

const char* VariantName(Variant v) {
  switch (v) {
    case Variant::kKcbp: return "kcbp";
    case Variant::kKcbpQueried: return "kcbp_queried";
    case Variant::kHull: return "hull";
    case Variant::kSdf: return "sdf";
  }
  return "?";
}

std::string ModelsDir() {
  const char* env = std::getenv("KCBP_MODELS");
  if (env && env[0]) return env;
#ifdef KCBP_DEFAULT_MODELS
  return KCBP_DEFAULT_MODELS;
#else
  return "models";
#endif
}

std::string ScenePath(const std::string& file) { return ModelsDir() + "/scenes/" + file; }

ModelPtr LoadScene(const std::string& path, Variant variant, std::string* error, double* compile_seconds) {
  char err[1024] = "";
  SpecPtr spec;
  if (variant == Variant::kKcbpQueried) {
    // The scene's text with persist 0 on its instance (written <instance name="kcbp"/>).
    const std::string file = path.substr(path.find_last_of('/') + 1);
    std::string xml = SceneText(file);
    const std::string from = "<instance name=\"kcbp\"/>";
    const size_t at = xml.find(from);
    if (at == std::string::npos) {
      if (error) *error = path + ": no <instance name=\"kcbp\"/> to configure";
      return nullptr;
    }
    xml.replace(at, from.size(), "<instance name=\"kcbp\"><config key=\"persist\" value=\"0\"/></instance>");
    spec.reset(mj_parseXMLString(xml.c_str(), nullptr, err, sizeof err));
  } else {
    spec.reset(mj_parseXML(path.c_str(), nullptr, err, sizeof err));
  }
  if (!spec) {
    if (error) *error = err;
    return nullptr;
  }
  if (variant == Variant::kHull || variant == Variant::kSdf) StripKcbp(spec.get(), variant == Variant::kSdf);
  return Compile(spec.get(), error, compile_seconds);
}

std::string SceneText(const std::string& file) {
  std::ifstream in(ScenePath(file));
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const std::string from = "meshdir=\"../";  // parsed from a string: no file to be relative to
  if (const size_t at = xml.find(from); at != std::string::npos) xml.replace(at, from.size(), "meshdir=\"" + ModelsDir() + "/");
  return xml;
}

ModelPtr LoadSceneWithConfig(const std::string& file, const std::string& key, const std::string& value, std::string* error) {
  std::string xml = SceneText(file);
  auto replace = [&](const std::string& from, const std::string& to) {
    const size_t at = xml.find(from);
    if (at == std::string::npos) return false;
    xml.replace(at, from.size(), to);
    return true;
  };
  if (!replace("<instance name=\"kcbp\"/>", "<instance name=\"kcbp\"><config key=\"" + key + "\" value=\"" + value + "\"/></instance>")) {
    if (error) *error = file + ": no <instance name=\"kcbp\"/> to configure";
    return nullptr;
  }
  return LoadXmlString(xml, error);
}

void ScriptedControls(const mjModel* m, mjData* d) {
  const int lift = mj_name2id(m, mjOBJ_ACTUATOR, "lift"), fingers = mj_name2id(m, mjOBJ_ACTUATOR, "fingers_actuator");
  if (lift < 0 || fingers < 0) return;
  d->ctrl[lift] = -0.075 * std::min(1.0, d->time / 0.5);
  d->ctrl[fingers] = d->time < 0.6 ? 0.0 : 255 * std::min(1.0, (d->time - 0.6) / 0.3);
}

ModelPtr LoadXmlString(const std::string& xml, std::string* error) {
  char err[1024] = "";
  SpecPtr spec(mj_parseXMLString(xml.c_str(), nullptr, err, sizeof err));
  if (!spec) {
    if (error) *error = err;
    return nullptr;
  }
  return Compile(spec.get(), error, nullptr);
}

}  // namespace kcbp::sim

#include <dlfcn.h>
#include <mutex>

namespace kcbp::sim {

std::string PluginPath() {
  const char* env = std::getenv("KCBP_PLUGIN_DIR");
  std::string dir = env && env[0] ? env : "";
#ifdef KCBP_DEFAULT_PLUGIN_DIR
  if (dir.empty()) dir = KCBP_DEFAULT_PLUGIN_DIR;
#endif
  if (dir.empty()) dir = "build/lib";
  return dir + "/libkcbp_collision.so";
}

void LoadKcbpPlugin() {
  static std::once_flag once;
  std::call_once(once, [] { mj_loadPluginLibrary(PluginPath().c_str()); });
}

// The loaded library's exports (plugin/kcbp_collision_api.h); RTLD_NOLOAD finds the image that
// mj_loadPluginLibrary loaded instead of loading (and registering) a second one.
template <class Fn>
Fn KcbpExport(const char* symbol) {
  LoadKcbpPlugin();
  void* lib = dlopen(PluginPath().c_str(), RTLD_NOW | RTLD_NOLOAD);
  Fn fn = lib ? reinterpret_cast<Fn>(dlsym(lib, symbol)) : nullptr;
  if (lib) dlclose(lib);  // drops only the reference taken here
  return fn;
}

bool ClearKcbpBuildCache() {
  auto fn = KcbpExport<void (*)()>("kcbp_clear_build_cache");
  if (fn) fn();
  return fn != nullptr;
}

long long SetKcbpBuildCacheCapacity(size_t bytes) {
  auto fn = KcbpExport<size_t (*)(size_t)>("kcbp_set_build_cache_capacity");
  return fn ? static_cast<long long>(fn(bytes)) : -1;
}

}  // namespace kcbp::sim
