// SupportSearch over a GL technique: pack on the caller's thread, estimate on the GL thread,
// resolve exactly on the caller's thread.
#pragma once
#include <memory>
#include <mutex>
#include <string>

#include "gl/gl_worker.h"
#include "kcbp/gl_search.h"
#include "kcbp/support_search.h"
#include "search/technique.h"

namespace kcbp::gl {

class GlSupportSearch final : public SupportSearch {
 public:
  // Opens the context, checks its GL version and compiles the shaders; throws BackendError.
  GlSupportSearch(const TechniqueInfo& technique, ContextKind context);
  ~GlSupportSearch() override;

  std::string name() const override;
  void search(const SupportProblem& in_problem, SupportResult& out_result) const override;
  GlSearchStats last_stats() const;
  bool is_software() const { return worker_->context().is_software(); }

 private:
  const TechniqueInfo& info_;
  std::unique_ptr<GlWorker> worker_;
  std::unique_ptr<SearchTechnique> technique_;  // made and destroyed on the worker's thread
  mutable std::mutex mutex_;                    // one search at a time; guards stats_
  mutable GlSearchStats stats_;
};

}  // namespace kcbp::gl
