// The candidate generator must not touch the heap per call (issue 2): this
// file replaces the global allocation functions of this test binary with
// counting ones, and counts while generate() runs.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "predictor/mode_candidates.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load()) ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t al) {
  if (g_counting.load()) ++g_allocations;
  const std::size_t a = static_cast<std::size_t>(al);
  if (void* p = std::aligned_alloc(a, (n + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace trajfuse {
namespace {

TEST(CandidateGenerator, GenerateDoesNotAllocate) {
  const CandidateGenerator gen{PredictorConfig{}};
  std::vector<Point2> h;
  for (int i = 0; i < 8; ++i) h.emplace_back(3.0 * i, 0.1 * i * i);
  CandidateSet set;
  gen.generate(h, set);  // warm-up outside the counted region
  g_allocations = 0;
  g_counting = true;
  for (int i = 0; i < 100; ++i) gen.generate(h, set);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  // The counter itself works: a vector allocation is seen.
  g_counting = true;
  std::vector<double>* v = new std::vector<double>(10);
  g_counting = false;
  delete v;
  EXPECT_GE(g_allocations.load(), 1);
}

}  // namespace
}  // namespace trajfuse
