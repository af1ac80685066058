// CountingAllocator.hpp — the counting replacement of the global allocation functions that the no-heap tests
// use to prove "no heap after init" (docs/architecture.md §5). Every form of operator new (plain, array,
// nothrow, aligned) counts one call in auv::test::allocationCount(); every operator delete frees. The
// allocation window is the caller's: read the count before and after (or reset it) around the code under
// test.
//
// Include it in exactly ONE translation unit of a test executable (it defines the replaceable global
// functions, which must not be inline). Each no-heap test is its own executable of one .cpp
// (tests/CMakeLists.txt), so that is the test file itself.
//
// Why the functions are noinline: GCC (-O2, and at every level under -fsanitize=address) inlines a
// replacement operator delete into the caller and then sees std::free() applied to a pointer that came from
// operator new (gtest's, or the test's own) and rejects it with -Werror=mismatched-new-delete. Out of line,
// each call is the operator call the standard defines, so there is nothing to mismatch.
//
// Memory comes from malloc (aligned_alloc for the aligned forms) and goes back with free. Outside the
// sanitizers the C allocator is glibc's own entry point (__libc_malloc), so a test that also interposes
// malloc (NoHeapTest) does not count an operator new twice; under ASan/TSan the runtime owns malloc and
// std::malloc is the only right one (it sees every block, so its checks keep working).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace auv::test {

/// operator new calls (all forms) since start or the last resetAllocationCount().
inline std::atomic<long> g_allocation_count{0};

[[nodiscard]] inline long allocationCount() {
  return g_allocation_count.load(std::memory_order_relaxed);
}
inline void resetAllocationCount() {
  g_allocation_count.store(0, std::memory_order_relaxed);
}

}  // namespace auv::test

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define AUV_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define AUV_TEST_SANITIZED 1
#endif
#endif
#ifndef AUV_TEST_SANITIZED
#define AUV_TEST_SANITIZED 0
#endif

#if !AUV_TEST_SANITIZED
extern "C" void* __libc_malloc(std::size_t size);  // NOLINT(bugprone-reserved-identifier): glibc's entry
#endif

namespace auv::test::detail {

[[gnu::noinline]] inline void* rawAlloc(std::size_t size) {
#if AUV_TEST_SANITIZED
  return std::malloc(size);  // NOLINT(cppcoreguidelines-no-malloc): this is operator new
#else
  return __libc_malloc(size);
#endif
}

[[gnu::noinline]] inline void* countedAlloc(std::size_t size) noexcept {
  g_allocation_count.fetch_add(1, std::memory_order_relaxed);
  return rawAlloc(size == 0 ? 1 : size);
}

[[gnu::noinline]] inline void* countedAlignedAlloc(std::size_t size, std::align_val_t alignment) noexcept {
  g_allocation_count.fetch_add(1, std::memory_order_relaxed);
  const auto align = static_cast<std::size_t>(alignment);
  const std::size_t rounded = ((size == 0 ? 1 : size) + align - 1) / align * align;  // aligned_alloc's rule
  return std::aligned_alloc(align, rounded);
}

[[gnu::noinline]] inline void release(void* p) noexcept {
  std::free(p);  // NOLINT(cppcoreguidelines-no-malloc, cppcoreguidelines-owning-memory): this is delete
}

}  // namespace auv::test::detail

// NOLINTBEGIN(misc-new-delete-overloads, cert-dcl58-cpp): the replaceable global allocation functions
[[gnu::noinline]] void* operator new(std::size_t size) {
  if (void* p = auv::test::detail::countedAlloc(size)) {
    return p;
  }
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t size) {
  if (void* p = auv::test::detail::countedAlloc(size)) {
    return p;
  }
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new(std::size_t size, const std::nothrow_t& /*tag*/) noexcept {
  return auv::test::detail::countedAlloc(size);
}
[[gnu::noinline]] void* operator new[](std::size_t size, const std::nothrow_t& /*tag*/) noexcept {
  return auv::test::detail::countedAlloc(size);
}
[[gnu::noinline]] void* operator new(std::size_t size, std::align_val_t alignment) {
  if (void* p = auv::test::detail::countedAlignedAlloc(size, alignment)) {
    return p;
  }
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t size, std::align_val_t alignment) {
  if (void* p = auv::test::detail::countedAlignedAlloc(size, alignment)) {
    return p;
  }
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new(std::size_t size, std::align_val_t alignment,
                                     const std::nothrow_t& /*tag*/) noexcept {
  return auv::test::detail::countedAlignedAlloc(size, alignment);
}
[[gnu::noinline]] void* operator new[](std::size_t size, std::align_val_t alignment,
                                       const std::nothrow_t& /*tag*/) noexcept {
  return auv::test::detail::countedAlignedAlloc(size, alignment);
}

[[gnu::noinline]] void operator delete(void* p) noexcept {
  auv::test::detail::release(p);
}
[[gnu::noinline]] void operator delete[](void* p) noexcept {
  auv::test::detail::release(p);
}
[[gnu::noinline]] void operator delete(void* p, std::size_t /*size*/) noexcept {
  auv::test::detail::release(p);
}
[[gnu::noinline]] void operator delete[](void* p, std::size_t /*size*/) noexcept {
  auv::test::detail::release(p);
}
[[gnu::noinline]] void operator delete(void* p, const std::nothrow_t& /*tag*/) noexcept {
  auv::test::detail::release(p);
}
[[gnu::noinline]] void operator delete[](void* p, const std::nothrow_t& /*tag*/) noexcept {
  auv::test::detail::release(p);
}
[[gnu::noinline]] void operator delete(void* p, std::align_val_t /*alignment*/) noexcept {
  auv::test::detail::release(p);
}
[[gnu::noinline]] void operator delete[](void* p, std::align_val_t /*alignment*/) noexcept {
  auv::test::detail::release(p);
}
[[gnu::noinline]] void operator delete(void* p, std::size_t /*size*/,
                                       std::align_val_t /*alignment*/) noexcept {
  auv::test::detail::release(p);
}
[[gnu::noinline]] void operator delete[](void* p, std::size_t /*size*/,
                                         std::align_val_t /*alignment*/) noexcept {
  auv::test::detail::release(p);
}
[[gnu::noinline]] void operator delete(void* p, std::align_val_t /*alignment*/,
                                       const std::nothrow_t& /*tag*/) noexcept {
  auv::test::detail::release(p);
}
[[gnu::noinline]] void operator delete[](void* p, std::align_val_t /*alignment*/,
                                         const std::nothrow_t& /*tag*/) noexcept {
  auv::test::detail::release(p);
}
// NOLINTEND(misc-new-delete-overloads, cert-dcl58-cpp)
