// A thread of its own that owns one GL context and runs every GL call of a search. GL contexts
// are current per thread, and an OSMesa context made current on a caller's thread (MuJoCo's
// rendering thread, say) would replace that thread's context and corrupt its images.
#pragma once
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <thread>

#include "gl/gl_context.h"

namespace kcbp::gl {

class GlWorker {
 public:
  // Opens the context on the new thread; throws BackendError with the reason if it cannot.
  explicit GlWorker(ContextKind kind);
  ~GlWorker();  // destroys the context on its thread, then joins
  GlWorker(const GlWorker&) = delete;
  GlWorker& operator=(const GlWorker&) = delete;

  // Runs job(context) on the GL thread and waits; exceptions thrown there are rethrown here.
  template <class F>
  auto run(F&& job) -> decltype(job(std::declval<GlContext&>())) {
    using R = decltype(job(std::declval<GlContext&>()));
    std::packaged_task<R()> task([&job, this] { return job(*context_); });
    std::future<R> done = task.get_future();
    post([&task] { task(); });
    return done.get();
  }

  const GlContext& context() const { return *context_; }

 private:
  void post(std::function<void()> job);
  void loop(ContextKind kind, std::promise<std::string>* opened);

  std::unique_ptr<GlContext> context_;  // touched only on thread_ (and read-only elsewhere)
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> jobs_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace kcbp::gl
