#include "search/gl_support_search.h"

#include <glad/gl.h>

#include <chrono>

#include "kcbp/error.h"

namespace kcbp::gl {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::string version_text(int v) { return std::to_string(v / 10) + "." + std::to_string(v % 10); }

}  // namespace

GlSupportSearch::GlSupportSearch(const TechniqueInfo& technique, ContextKind context)
    : info_(technique), worker_(std::make_unique<GlWorker>(context)) {
  stats_.context = worker_->context().description();
  worker_->run([this](GlContext& c) {
    if (c.gl_version() < info_.min_gl_version)
      throw BackendError(std::string(info_.name) + ": GL " + version_text(c.gl_version()) + " is too old, it needs " +
                         version_text(info_.min_gl_version) + " (" + c.description() + ")");
    technique_ = info_.make(c);
  });
}

GlSupportSearch::~GlSupportSearch() {
  if (worker_) worker_->run([this](GlContext&) { technique_.reset(); });
}

std::string GlSupportSearch::name() const { return std::string(info_.name) + " on " + stats_.context; }

void GlSupportSearch::search(const SupportProblem& pr, SupportResult& out) const {
  validate_support_problem(pr);
  const std::lock_guard<std::mutex> lock(mutex_);
  auto t0 = std::chrono::steady_clock::now();
  const PackedProblem packed = pack_problem(pr, info_.error_model);
  stats_.pack_ms = ms_since(t0);
  std::vector<CellEstimate> cells(packed.num_groups * packed.num_normals);
  t0 = std::chrono::steady_clock::now();
  if (!packed.slots.empty()) {
    worker_->run([&](GlContext& c) {
      technique_->estimate(packed, cells);
      if (const GLenum error = c.gl().GetError(); error != GL_NO_ERROR)
        throw BackendError(std::string(info_.name) + ": GL error " + std::to_string(error) + " during the search on " + c.description());
    });
  }
  stats_.gpu_ms = ms_since(t0);
  t0 = std::chrono::steady_clock::now();
  SupportResult result;
  resolve_cells(pr, packed, cells, result, stats_);
  out = std::move(result);
  stats_.resolve_ms = ms_since(t0);
}

GlSearchStats GlSupportSearch::last_stats() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace kcbp::gl

namespace kcbp {

const GlSearchStats* gl_search_stats(const SupportSearch& search) {
  // A copy per thread so the caller can read it while another search runs.
  thread_local GlSearchStats copy;
  const auto* gl = dynamic_cast<const gl::GlSupportSearch*>(&search);
  if (!gl) return nullptr;
  copy = gl->last_stats();
  return &copy;
}

}  // namespace kcbp
