#include "gl_test_contexts.h"

#include <cstdlib>
#include <map>
#include <mutex>

#include "kcbp/backends.h"
#include "kcbp/error.h"

namespace kcbp::test {
namespace {

struct Cached {
  std::shared_ptr<SupportSearch> search;
  std::string why;
};

std::map<std::string, Cached>& cache() {
  static std::map<std::string, Cached> entries;
  return entries;
}

// GL contexts must go before the drivers' own exit handlers run: release them when gtest ends.
class ReleaseSearches : public ::testing::Environment {
 public:
  void TearDown() override { cache().clear(); }
};
const ::testing::Environment* const kRelease = ::testing::AddGlobalTestEnvironment(new ReleaseSearches);

}  // namespace

const std::vector<std::string>& gl_backends() {
  static const std::vector<std::string> names = {"gl-zbuffer", "gl-pingpong", "gl-compute"};
  return names;
}

const std::vector<std::string>& gl_contexts() {
  static const std::vector<std::string> names = {"osmesa", "egl-surfaceless", "egl-device"};
  return names;
}

std::vector<GlCombo> all_gl_combos() {
  std::vector<GlCombo> out;
  for (const std::string& b : gl_backends())
    for (const std::string& c : gl_contexts()) out.push_back({b, c});
  return out;
}

namespace {
std::string identifier(std::string name) {  // gtest names allow no '-'
  for (char& ch : name)
    if (ch == '-') ch = '_';
  return name;
}
}  // namespace

std::string combo_test_name(const ::testing::TestParamInfo<GlCombo>& info) {
  return identifier(info.param.backend.substr(3) + "_" + info.param.context);
}

std::string context_test_name(const ::testing::TestParamInfo<std::string>& info) { return identifier(info.param); }

bool missing_gl_allowed() {
  const char* v = std::getenv("KCBP_GL_ALLOW_MISSING");
  return v && std::string(v) == "1";
}

std::shared_ptr<SupportSearch> cached_gl_search(const GlCombo& combo, std::string* out_why) {
  const std::string key = combo.backend + "@" + combo.context;
  auto it = cache().find(key);
  if (it == cache().end()) {
    Cached entry;
    try {
      BackendRequest request;
      request.backend = combo.backend;
      request.gl = combo.context;
      entry.search = make_support_search(request);
    } catch (const BackendError& e) {
      entry.why = combo.backend + " on " + combo.context + " is unavailable: " + e.what();
    }
    it = cache().emplace(key, std::move(entry)).first;
  }
  if (out_why) *out_why = it->second.why;
  return it->second.search;
}

ScopedEnv::ScopedEnv(const char* name, const char* value) : name_(name) {
  const char* old = std::getenv(name);
  had_old_ = old != nullptr;
  if (old) old_ = old;
  if (value) setenv(name, value, 1);
  else unsetenv(name);
}

ScopedEnv::~ScopedEnv() {
  if (had_old_) setenv(name_.c_str(), old_.c_str(), 1);
  else unsetenv(name_.c_str());
}

}  // namespace kcbp::test
