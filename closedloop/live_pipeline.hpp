#pragma once
// `trajfuse live --pipeline on` (issue 19, real time at 5,000 vehicles on 2
// cores): the tick's two halves on two threads. The caller's thread owns
// libsumo (every libsumo call stays on it): it steps SUMO, reads the states
// and copies the tracks of tick t into a slot, then hands the slot over and
// steps on to tick t+1 while a worker thread runs the prediction chain and
// the output of tick t. At most one slot is in the worker's hands: the
// caller waits for tick t-1's work before it hands tick t over, so the ticks
// are processed in order, one at a time, exactly as in the serial mode (the
// outputs are byte-identical, tests/closedloop/test_live_cli.cpp).
//
// An exception of the work is caught on the worker and rethrown on the
// caller's thread at the next submit() or at drain(), so every error path of
// the serial mode (exit 3, one line, no output) stays as it was; if the
// caller fails first (SUMO), the destructor lets the worker finish its slot
// and joins it, dropping that slot's error (the caller's is the one told).
// libsumo-free: bench/bench_live_tick.cpp measures it without SUMO.
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace trajfuse::sim {

class TickPipeline {
 public:
  // `work(slot)` runs on the worker thread, one slot at a time, in submit order.
  explicit TickPipeline(std::function<void(std::size_t slot)> work);
  ~TickPipeline();
  TickPipeline(const TickPipeline&) = delete;
  TickPipeline& operator=(const TickPipeline&) = delete;

  // Waits until the worker is done with the slot before, rethrows its
  // exception if it failed, then hands `slot` over. Returns the seconds
  // waited (the worker being the slower stage).
  double submit(std::size_t slot);
  // Waits for the last slot handed over; rethrows its exception.
  double drain();

 private:
  double wait_idle(std::unique_lock<std::mutex>& lock);
  void run();

  std::function<void(std::size_t)> work_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool busy_ = false, stop_ = false;
  std::size_t slot_ = 0;
  std::exception_ptr error_;
  std::thread worker_;  // last: started once the members above exist
};

}  // namespace trajfuse::sim
