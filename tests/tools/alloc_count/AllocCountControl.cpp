// AllocCountControl.cpp — the positive control of the allocation counter (AllocCount.cpp): a program whose
// allocations are known, so a test can check that the shim counts exactly those made by a thread named
// `auv_fw_loop` and nothing else. Without it, "0 allocations in auv_fw's loop" would also be what a broken
// shim reports.
//
// What it does, in a thread it names `auv_fw_loop` with pthread_setname_np (as auv_fw does):
//   one call each of malloc, calloc, realloc, reallocarray, aligned_alloc, posix_memalign, memalign, valloc,
//   pvalloc and operator new (→ malloc): malloc = 2, every other function 1, allocs = 10, frees = 10;
// then it renames itself with prctl(PR_SET_NAME) to `auv_fw_exit` and allocates 3 more times (not counted);
// a second thread named `auv_fw_loop` with prctl (not pthread_setname_np) makes 2 mallocs (counted: allocs
// = 12, malloc = 4, frees = 12); the main thread allocates 5 times (not counted).
// The expected figures are printed, one `key=value` per line, on stdout for the test to compare.
#include <malloc.h>
#include <pthread.h>
#include <sys/prctl.h>

#include <cstdio>
#include <cstdlib>
#include <new>

namespace {

// volatile sinks: the compiler may not elide an allocation whose result is observed.
void* volatile g_sink = nullptr;

void use(void* p) {
  g_sink = p;
  std::free(p);
}

void* loopThread(void* /*unused*/) {
  pthread_setname_np(pthread_self(), "auv_fw_loop");
  use(std::malloc(16));
  use(std::calloc(4, 8));
  use(std::realloc(nullptr, 24));
  use(reallocarray(nullptr, 3, 8));
  use(std::aligned_alloc(64, 128));
  void* p = nullptr;
  if (posix_memalign(&p, 64, 32) == 0) {
    use(p);
  }
  use(memalign(32, 64));
  use(valloc(100));
  use(pvalloc(100));
  int* volatile n = new int(7);
  g_sink = n;
  delete n;
  prctl(PR_SET_NAME, "auv_fw_exit", 0UL, 0UL, 0UL);
  for (int i = 0; i < 3; ++i) {
    use(std::malloc(8));
  }
  return nullptr;
}

void* prctlNamedThread(void* /*unused*/) {
  prctl(PR_SET_NAME, "auv_fw_loop", 0UL, 0UL, 0UL);
  use(std::malloc(8));
  use(std::malloc(8));
  prctl(PR_SET_NAME, "other", 0UL, 0UL, 0UL);
  return nullptr;
}

}  // namespace

int main() {
  for (int i = 0; i < 5; ++i) {
    use(std::malloc(32));
  }
  pthread_t t{};
  if (pthread_create(&t, nullptr, loopThread, nullptr) != 0 || pthread_join(t, nullptr) != 0) {
    return 2;
  }
  if (pthread_create(&t, nullptr, prctlNamedThread, nullptr) != 0 || pthread_join(t, nullptr) != 0) {
    return 2;
  }
  std::printf(
      "allocs=12\nfrees=12\nmalloc=4\ncalloc=1\nrealloc=1\nreallocarray=1\naligned_alloc=1\nposix_memalign="
      "1\n"
      "memalign=1\nvalloc=1\npvalloc=1\n");
  return 0;
}
