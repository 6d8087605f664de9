#include "closedloop/live_pipeline.hpp"

#include <chrono>
#include <utility>

namespace trajfuse::sim {

TickPipeline::TickPipeline(std::function<void(std::size_t)> work)
    : work_(std::move(work)), worker_([this] { run(); }) {}

TickPipeline::~TickPipeline() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  worker_.join();
}

void TickPipeline::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    cv_.wait(lock, [this] { return busy_ || stop_; });
    if (!busy_) return;  // stop_ with nothing handed over
    const std::size_t slot = slot_;
    lock.unlock();
    std::exception_ptr error;
    try {
      work_(slot);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    if (error && !error_) error_ = error;
    busy_ = false;
    cv_.notify_all();
    if (stop_) return;
  }
}

double TickPipeline::wait_idle(std::unique_lock<std::mutex>& lock) {
  const auto t0 = std::chrono::steady_clock::now();
  cv_.wait(lock, [this] { return !busy_; });
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  return waited;
}

double TickPipeline::submit(std::size_t slot) {
  std::unique_lock<std::mutex> lock(mutex_);
  const double waited = wait_idle(lock);
  slot_ = slot;
  busy_ = true;
  lock.unlock();
  cv_.notify_all();
  return waited;
}

double TickPipeline::drain() {
  std::unique_lock<std::mutex> lock(mutex_);
  return wait_idle(lock);
}

}  // namespace trajfuse::sim
