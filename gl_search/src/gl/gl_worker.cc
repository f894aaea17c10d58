#include "gl/gl_worker.h"

#include "kcbp/error.h"

namespace kcbp::gl {

GlWorker::GlWorker(ContextKind kind) {
  std::promise<std::string> opened;
  std::future<std::string> result = opened.get_future();
  thread_ = std::thread([this, kind, &opened] { loop(kind, &opened); });
  const std::string error = result.get();
  if (!error.empty()) {
    thread_.join();  // the loop returned after reporting the failure
    throw BackendError(error);
  }
}

GlWorker::~GlWorker() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

void GlWorker::post(std::function<void()> job) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    jobs_.push_back(std::move(job));
  }
  wake_.notify_one();
}

void GlWorker::loop(ContextKind kind, std::promise<std::string>* opened) {
  try {
    auto context = open_context(kind);
    if (!context.ok()) {
      opened->set_value(context.error());
      return;
    }
    context_ = std::move(context.value());
  } catch (const std::exception& e) {  // e.g. InputError from a bad KCBP_GL_FAULT value
    opened->set_value(e.what());
    return;
  }
  opened->set_value("");
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || !jobs_.empty(); });
      if (jobs_.empty()) break;  // stop_ and nothing left
      job = std::move(jobs_.front());
      jobs_.pop_front();
    }
    job();  // a packaged_task: exceptions travel to the waiting caller
  }
  context_.reset();  // the context dies on the thread it is current on
}

}  // namespace kcbp::gl
