// FusionPipeline::fuse allocates nothing after construction (issue 4:
// "allocation-free in inference"). Heap allocations are counted by
// interposing malloc/calloc/realloc for this test executable; the counter
// only runs while a test arms it on its own thread, and every call is passed
// on to glibc unchanged. Not built under AddressSanitizer, which owns malloc.
#include <gtest/gtest.h>

#include <cstddef>

#include "predictor/fusion_pipeline.hpp"
#include "tests/predictor/test_fusion_fixture.hpp"

// GCC says __SANITIZE_ADDRESS__; clang 14 says only __has_feature.
#if defined(__SANITIZE_ADDRESS__)
#define TRAJFUSE_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TRAJFUSE_UNDER_ASAN 1
#endif
#endif

#if !defined(TRAJFUSE_UNDER_ASAN)
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
}

namespace {
thread_local bool g_malloc_counting = false;
thread_local long g_malloc_calls = 0;
}  // namespace

extern "C" {
void* malloc(std::size_t size) {
  if (g_malloc_counting) ++g_malloc_calls;
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  if (g_malloc_counting) ++g_malloc_calls;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  if (g_malloc_counting) ++g_malloc_calls;
  return __libc_realloc(p, size);
}
}
#endif

namespace trajfuse {
namespace {

#if !defined(TRAJFUSE_UNDER_ASAN)
struct CountAllocations {
  CountAllocations() {
    g_malloc_calls = 0;
    g_malloc_counting = true;
  }
  ~CountAllocations() { g_malloc_counting = false; }
  long count() const { return g_malloc_calls; }
};

TEST(FusionAllocation, CounterSeesAHeapAllocation) {
  long seen = 0;
  {
    CountAllocations counter;
    Eigen::MatrixXd m(40, 40);  // Eigen's dynamic storage comes from malloc
    m.setZero();
    seen = counter.count();
  }
  EXPECT_GE(seen, 1);
}

TEST(FusionAllocation, SingleAgentFuseDoesNotAllocate) {
  FusionPipeline pipeline(test::small_trained_model());
  const test::SyntheticSet set = test::make_synthetic_set("a", 20, 9);
  FusionResult out;
  pipeline.fuse(set.samples[0].history, set.baselines[0].most_probable(), out);  // warm up
  long seen = 0;
  {
    CountAllocations counter;
    for (std::size_t i = 0; i < set.samples.size(); ++i) {
      pipeline.fuse(set.samples[i].history, set.baselines[i].most_probable(), out);
    }
    seen = counter.count();
  }
  EXPECT_EQ(seen, 0);
}
// The shipped variant's pieces: the follow candidate, the sharp turns and the
// baseline's modes (their ranking must not allocate either), batched.
TEST(FusionAllocation, ExtendedBatchWithTheBaselineModesDoesNotAllocate) {
  FusionConfig c = test::small_fusion_config();
  c.variant = FusionVariant::kExtended;
  c.extended.follow.enabled = true;
  c.extended.sharp_turns.enabled = true;
  c.extended.baseline_modes.enabled = true;
  c.extended.baseline_modes.count = 3;
  FusionPipeline pipeline(test::small_model_of(c, 120, 31, 40, 32));
  const test::SyntheticSet set = test::make_synthetic_set("a", 40, 9);
  std::vector<HistoryView> histories;
  std::vector<const Trajectory*> baselines;
  std::vector<AgentContext> contexts;
  for (std::size_t i = 0; i < set.samples.size(); ++i) {
    histories.emplace_back(set.samples[i].history);
    baselines.push_back(&set.baselines[i].most_probable());
    contexts.push_back(agent_context(set.samples[i], &set.baselines[i]));
  }
  std::vector<FusionResult> out(set.samples.size());
  pipeline.fuse_batch(histories, baselines, out, contexts);  // warm up
  long seen = 0;
  {
    CountAllocations counter;
    pipeline.fuse_batch(histories, baselines, out, contexts);
    seen = counter.count();
  }
  EXPECT_EQ(seen, 0);
}
#else
TEST(FusionAllocation, SkippedUnderAddressSanitizer) { GTEST_SKIP() << "ASan owns malloc"; }
#endif

}  // namespace
}  // namespace trajfuse
