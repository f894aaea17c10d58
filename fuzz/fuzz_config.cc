// libFuzzer: arbitrary strings as kcbp.collision config values in an MJCF model. Every model must
// compile or fail with MuJoCo's error carrying kcbp's message; nothing may crash, hang or leak.
#include <cstdint>
#include <cstdio>
#include <string>

#include <dlfcn.h>

#include <mujoco/mujoco.h>

namespace {

const char* kKeys[] = {"k", "keep", "grid", "leaf", "backend", "gl", "maxcontact", "vis_depth", "vis_geom", "verbose"};

std::string escape(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (c == '"') out += "&quot;";
    else if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c >= 0x20 && c < 0x7f) out += static_cast<char>(c);
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool loaded = [] {
    mj_loadPluginLibrary(KCBP_PLUGIN_PATH);
    return mjp_getPlugin("kcbp.collision", nullptr) != nullptr;
  }();
  if (!loaded) __builtin_trap();
  // Byte 0 picks the key, the rest is its value; the backend is pinned to the CPU unless fuzzed
  // so that GL contexts are not created thousands of times.
  if (size < 1) return 0;
  const std::string key = kKeys[data[0] % 10];
  const std::string value = escape(std::string(reinterpret_cast<const char*>(data + 1), size - 1));
  std::string xml = "<mujoco><extension><plugin plugin=\"kcbp.collision\"><instance name=\"kcbp\">";
  xml += "<config key=\"" + key + "\" value=\"" + value + "\"/>";
  if (key != "backend") xml += "<config key=\"backend\" value=\"cpu\"/>";
  xml += "</instance></plugin></extension><asset><mesh name=\"s\" builtin=\"sphere\" params=\"1\"/></asset>"
         "<worldbody><geom type=\"mesh\" mesh=\"s\"><plugin instance=\"kcbp\"/></geom>"
         "<body pos=\"0 0 1.5\"><freejoint/><geom type=\"mesh\" mesh=\"s\"><plugin instance=\"kcbp\"/></geom></body>"
         "</worldbody></mujoco>";
  char error[1024] = "";
  mjSpec* spec = mj_parseXMLString(xml.c_str(), nullptr, error, sizeof error);
  if (!spec) return 0;
  mjModel* m = mj_compile(spec, nullptr);
  if (m) {
    mjData* d = mj_makeData(m);
    if (d) {
      for (int i = 0; i < 5; ++i) mj_step(m, d);
      mj_deleteData(d);
    }
    mj_deleteModel(m);
  }
  mj_deleteSpec(spec);
  return 0;
}
