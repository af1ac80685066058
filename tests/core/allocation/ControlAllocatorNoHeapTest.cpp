// ControlAllocatorNoHeapTest.cpp — proves allocate() and setThrusterEnabled() never touch the heap
// (docs/architecture.md §5: no heap after init). This executable replaces glibc's malloc family with counting
// wrappers around glibc's own __libc_* entry points, so any allocation from the library code (Eigen's
// aligned_malloc, operator new, …) is counted, not only allocations in this translation unit. Under a
// sanitizer the runtime owns malloc, so the test is skipped there.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#include "AllocationTestLayouts.hpp"
#include "core/allocation/ControlAllocator.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define AUV_ALLOC_HOOKS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define AUV_ALLOC_HOOKS 0
#endif
#endif
#ifndef AUV_ALLOC_HOOKS
#define AUV_ALLOC_HOOKS 1
#endif

namespace {
std::atomic<long> g_allocations{0};  // test-only counters (mutable globals are fine outside the core)
std::atomic<bool> g_counting{false};
}  // namespace

#if AUV_ALLOC_HOOKS
namespace {
void count() {  // only the hooks call it: unused (an error) in a sanitizer build
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
}
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* p);

void* malloc(std::size_t size) noexcept {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  count();
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  count();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  count();
  *out = __libc_memalign(alignment, size);
  return *out == nullptr ? 12 /* ENOMEM */ : 0;
}
void free(void* p) noexcept {
  __libc_free(p);
}
}
#endif

namespace auv::core {
namespace {

TEST(ControlAllocatorNoHeap, HooksCountAllocations) {
  if (!AUV_ALLOC_HOOKS) {
    GTEST_SKIP() << "sanitizer owns malloc";
  }
  g_allocations = 0;
  g_counting = true;
  int* p = new int(3);  // must be seen, or the other test proves nothing
  g_counting = false;
  delete p;
  EXPECT_GE(g_allocations.load(), 1);
}

TEST(ControlAllocatorNoHeap, AllocateAndReconfigureDoNotAllocate) {
  if (!AUV_ALLOC_HOOKS) {
    GTEST_SKIP() << "sanitizer owns malloc";
  }
  ThrusterLayout l = test::blueRov2Heavy();
  for (int i = 0; i < 8; ++i) {
    l.thrusters[static_cast<std::size_t>(i)].rate_limit_n_per_s = 400.0;
  }
  ControlAllocator a;
  ASSERT_TRUE(a.init(l, AllocationParams{}));
  Vector6 small;
  small << 5.0, -2.0, 3.0, 0.2, -0.1, 0.3;
  Vector6 huge;
  huge << 400.0, -300.0, 250.0, 20.0, -15.0, 30.0;
  int methods_seen = 0;
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < 200; ++k) {
    const AllocationResult r = a.allocate(((k / 40) % 2 == 0) ? small : huge);  // both paths
    methods_seen |= 1 << static_cast<int>(r.method);
    if (k == 50) {
      a.setThrusterEnabled(2, false);  // rebuild of pseudo-inverse and null basis
    }
    if (k == 120) {
      a.setThrusterEnabled(2, true);
      a.reset();
    }
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_NE(methods_seen & (1 << static_cast<int>(AllocationMethod::kUnconstrained)), 0);
  EXPECT_NE(methods_seen & ~(1 << static_cast<int>(AllocationMethod::kUnconstrained)), 0);
}

}  // namespace
}  // namespace auv::core
