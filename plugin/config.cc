#include "config.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>

#include <mujoco/mujoco.h>

namespace kcbp::plugin {
namespace {

std::string InstanceName(const mjModel* m, int instance) {
  const char* name = m->names + m->name_pluginadr[instance];
  return name[0] ? std::string(name) : "#" + std::to_string(instance);
}

std::string Trim(const char* text) {
  std::string s(text ? text : "");
  const char* space = " \t\r\n";
  size_t begin = s.find_first_not_of(space);
  if (begin == std::string::npos) return "";
  size_t end = s.find_last_not_of(space);
  return s.substr(begin, end - begin + 1);
}

// One key's raw text and the message prefix that names it.
struct Field {
  const mjModel* m;
  int instance;
  const InstanceConfig& config;
  std::string* error;

  std::string Raw(const char* key) const { return Trim(mj_getPluginConfig(m, instance, key)); }

  bool Fail(const char* key, const std::string& must, const std::string& got) const {
    *error = "kcbp.collision instance '" + config.name + "': config '" + key + "' must be " +
             must + ", got '" + got + "'";
    return false;
  }

  // An integer in [lo, hi], or one of `extra` (e.g. -1 for "off"). Empty text keeps *value.
  bool Int(const char* key, int lo, int hi, int* value, std::initializer_list<int> extra = {}) const {
    std::string text = Raw(key);
    if (text.empty()) return true;
    std::string must = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    for (int e : extra) must += " or " + std::to_string(e);
    errno = 0;
    char* end = nullptr;
    long parsed = std::strtol(text.c_str(), &end, 10);
    if (errno != 0 || end == text.c_str() || *end != '\0') return Fail(key, must, text);
    bool allowed = parsed >= lo && parsed <= hi;
    for (int e : extra) allowed = allowed || parsed == e;
    if (!allowed) return Fail(key, must, text);
    *value = static_cast<int>(parsed);
    return true;
  }

  bool Choice(const char* key, std::initializer_list<const char*> choices, std::string* value) const {
    std::string text = Raw(key);
    if (text.empty()) return true;
    std::string must = "one of";
    for (const char* c : choices) {
      if (text == c) {
        *value = text;
        return true;
      }
      must += std::string(must == "one of" ? " " : ", ") + c;
    }
    return Fail(key, must, text);
  }

  // A finite number in [lo, hi]. Empty text keeps *value.
  bool Double(const char* key, double lo, double hi, double* value) const {
    std::string text = Raw(key);
    if (text.empty()) return true;
    char range[96];
    std::snprintf(range, sizeof range, "a number in [%g, %g]", lo, hi);
    errno = 0;
    char* end = nullptr;
    const double parsed = std::strtod(text.c_str(), &end);
    if (errno != 0 || end == text.c_str() || *end != '\0' || !(parsed >= lo && parsed <= hi)) return Fail(key, range, text);
    *value = parsed;
    return true;
  }

  bool Bool(const char* key, bool* value) const {
    std::string text = Raw(key);
    if (text.empty()) return true;
    if (text == "1" || text == "true") { *value = true; return true; }
    if (text == "0" || text == "false") { *value = false; return true; }
    return Fail(key, "one of 0, 1, true, false", text);
  }
};

}  // namespace

std::string InstanceConfig::BuildKey() const {
  return std::to_string(k) + "/" + std::to_string(keep) + "/" + std::to_string(grid) + "/" +
         std::to_string(leaf) + "/" + backend + "/" + gl + "/" + quality;
}

std::string InstanceConfig::FullKey() const {
  char persist_text[32];
  std::snprintf(persist_text, sizeof persist_text, "%.17g", persist);  // exact: to_string's %f would merge 1e-7 with 0
  char track_text[32];
  std::snprintf(track_text, sizeof track_text, "%.17g", track);
  return name + "|" + BuildKey() + "|" + std::to_string(maxcontact) + "|" + std::to_string(vis_depth) + "|" +
         std::to_string(vis_geom) + "|" + (verbose ? "v" : "") + "|" + convex + "|" + (coherence ? "c" : "") + "|" + (memory ? "m" : "") + "|" + persist_text + "|" + plane + "|" + track_text;
}

bool ReadConfig(const mjModel* m, int instance, InstanceConfig* config, std::string* error) {
  *config = InstanceConfig();
  config->name = InstanceName(m, instance);
  Field f{m, instance, *config, error};
  if (!f.Int("k", 4, 1024, &config->k)) return false;
  // keep counts hull faces used as normals, so it cannot exceed k.
  if (!f.Int("keep", 0, config->k, &config->keep, {-1})) return false;
  if (!f.Int("grid", 1, 1000, &config->grid)) return false;
  if (!f.Int("leaf", 1, 64, &config->leaf)) return false;
  if (!f.Choice("backend", {"auto", "cpu", "gl-zbuffer", "gl-pingpong", "gl-compute"}, &config->backend))
    return false;
  if (!f.Choice("gl", {"auto", "egl", "osmesa"}, &config->gl)) return false;
  if (!f.Choice("quality", {"low", "medium", "high"}, &config->quality)) return false;
  if (!f.Int("maxcontact", 1, 64, &config->maxcontact, {0})) return false;
  if (!f.Int("vis_depth", 0, 64, &config->vis_depth, {-1})) return false;
  if (!f.Int("vis_geom", 0, m->ngeom - 1 < 0 ? 0 : static_cast<int>(m->ngeom - 1), &config->vis_geom, {-1}))
    return false;
  if (!f.Bool("verbose", &config->verbose)) return false;
  if (!f.Choice("convex", {"mujoco", "kcbp"}, &config->convex)) return false;
  if (!f.Bool("coherence", &config->coherence)) return false;
  if (!f.Bool("memory", &config->memory)) return false;
  if (!f.Double("persist", 0.0, 1e-2, &config->persist)) return false;
  if (!f.Choice("plane", {"kcbp", "mujoco"}, &config->plane)) return false;
  if (!f.Double("track", 0.0, 1e-2, &config->track)) return false;
  return true;
}

}  // namespace kcbp::plugin
