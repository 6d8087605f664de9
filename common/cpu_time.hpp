#pragma once
// CPU seconds used by the calling thread: the stage figures of timing.json
// next to wall seconds, because on a shared machine a stage's wall time is
// mostly the time other processes held the cores.
#include <ctime>

namespace trajfuse {

inline double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace trajfuse
