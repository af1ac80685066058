// AllocCount.cpp — an LD_PRELOAD allocation counter, so a test can prove that the REAL auv_fw binary makes no
// heap allocation in its loop thread after start-up (a requirement of the firmware, docs/architecture.md §5;
// contracts: the loop thread is named `auv_fw_loop` from the end of start-up until the loop ends, then
// `auv_fw_exit`).
//
// It interposes malloc, calloc, realloc, reallocarray, aligned_alloc, posix_memalign, memalign, valloc,
// pvalloc and free, forwards each to glibc's own implementation (__libc_*: no dlsym, so no allocation inside
// the allocator), and counts an allocating call (every one but free) when the calling thread's name
// (prctl PR_GET_NAME, read on each call: the name changes while the thread runs and may be set any way) is
// the one in $AUV_ALLOC_THREAD (default `auv_fw_loop`). operator new reaches malloc, so C++ allocations
// count. At exit (a destructor; the program must return from main or call exit) it writes, to the file named
// by $AUV_ALLOC_REPORT, `key=value` lines:
//   thread=<name>  allocs=<allocating calls from that thread>  frees=<free calls from it>
//   malloc= calloc= realloc= reallocarray= aligned_alloc= posix_memalign= memalign= valloc= pvalloc= (per
//   function, that thread)  total_allocs=<allocating calls from every thread>
// Counters are lock-free atomics; the shim itself never allocates. The definitions are noexcept to match
// glibc's declarations (__THROW).
#include <sys/prctl.h>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <cstring>

#include <fcntl.h>
#include <unistd.h>

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void* __libc_valloc(std::size_t size);
void* __libc_pvalloc(std::size_t size);
void __libc_free(void* p);
}

namespace {

enum Fn : int {
  kMalloc,
  kCalloc,
  kRealloc,
  kReallocArray,
  kAlignedAlloc,
  kPosixMemalign,
  kMemalign,
  kValloc,
  kPvalloc,
  kFnCount
};
constexpr const char* kFnNames[kFnCount] = {"malloc",       "calloc",        "realloc",
                                            "reallocarray", "aligned_alloc", "posix_memalign",
                                            "memalign",     "valloc",        "pvalloc"};

std::atomic<unsigned long> g_fn[kFnCount];
std::atomic<unsigned long> g_frees{0UL};
std::atomic<unsigned long> g_total{0UL};
char g_thread[17] = "auv_fw_loop";  // set once before main (constructor), read-only afterwards

bool inWatchedThread() {
  char name[17] = {};
  if (prctl(PR_GET_NAME, name, 0UL, 0UL, 0UL) != 0) {
    return false;
  }
  return std::strncmp(name, g_thread, 16) == 0;
}

void countAlloc(Fn fn) {
  g_total.fetch_add(1UL, std::memory_order_relaxed);
  if (inWatchedThread()) {
    g_fn[fn].fetch_add(1UL, std::memory_order_relaxed);
  }
}

// Minimal formatting without stdio (stdio may allocate).
std::size_t putText(char* out, std::size_t at, std::size_t cap, const char* s) {
  for (; *s != '\0' && at + 1U < cap; ++s) {
    out[at++] = *s;
  }
  return at;
}

std::size_t putNumber(char* out, std::size_t at, std::size_t cap, unsigned long v) {
  char digits[24];
  std::size_t n = 0U;
  do {
    digits[n++] = static_cast<char>('0' + static_cast<int>(v % 10UL));
    v /= 10UL;
  } while (v != 0UL && n < sizeof digits);
  while (n > 0U && at + 1U < cap) {
    out[at++] = digits[--n];
  }
  return at;
}

std::size_t putLine(char* out, std::size_t at, std::size_t cap, const char* key, unsigned long v) {
  at = putText(out, at, cap, key);
  at = putText(out, at, cap, "=");
  at = putNumber(out, at, cap, v);
  return putText(out, at, cap, "\n");
}

__attribute__((constructor)) void readConfig() {
  const char* t = std::getenv("AUV_ALLOC_THREAD");
  if (t != nullptr && *t != '\0') {
    std::strncpy(g_thread, t, 16);
    g_thread[16] = '\0';
  }
}

__attribute__((destructor)) void writeReport() {
  const char* path = std::getenv("AUV_ALLOC_REPORT");
  if (path == nullptr || *path == '\0') {
    return;
  }
  char buf[1024];
  std::size_t at = 0U;
  unsigned long allocs = 0UL;
  for (const std::atomic<unsigned long>& c : g_fn) {
    allocs += c.load();
  }
  at = putText(buf, at, sizeof buf, "thread=");
  at = putText(buf, at, sizeof buf, g_thread);
  at = putText(buf, at, sizeof buf, "\n");
  at = putLine(buf, at, sizeof buf, "allocs", allocs);
  at = putLine(buf, at, sizeof buf, "frees", g_frees.load());
  for (int i = 0; i < kFnCount; ++i) {
    at = putLine(buf, at, sizeof buf, kFnNames[i], g_fn[i].load());
  }
  at = putLine(buf, at, sizeof buf, "total_allocs", g_total.load());
  const int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    return;
  }
  std::size_t done = 0U;
  while (done < at) {
    const ssize_t w = write(fd, buf + done, at - done);
    if (w <= 0) {
      break;
    }
    done += static_cast<std::size_t>(w);
  }
  close(fd);
}

}  // namespace

extern "C" {

void* malloc(std::size_t size) noexcept {
  countAlloc(kMalloc);
  return __libc_malloc(size);
}

void* calloc(std::size_t n, std::size_t size) noexcept {
  countAlloc(kCalloc);
  return __libc_calloc(n, size);
}

void* realloc(void* p, std::size_t size) noexcept {
  countAlloc(kRealloc);
  return __libc_realloc(p, size);
}

void* reallocarray(void* p, std::size_t n, std::size_t size) noexcept {
  countAlloc(kReallocArray);
  if (size != 0U && n > static_cast<std::size_t>(-1) / size) {
    errno = ENOMEM;
    return nullptr;
  }
  return __libc_realloc(p, n * size);
}

void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  countAlloc(kAlignedAlloc);
  return __libc_memalign(alignment, size);
}

int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  countAlloc(kPosixMemalign);
  if (alignment < sizeof(void*) || (alignment & (alignment - 1U)) != 0U) {
    return EINVAL;
  }
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr && size != 0U) {
    return ENOMEM;
  }
  *out = p;
  return 0;
}

void* memalign(std::size_t alignment, std::size_t size) noexcept {
  countAlloc(kMemalign);
  return __libc_memalign(alignment, size);
}

void* valloc(std::size_t size) noexcept {
  countAlloc(kValloc);
  return __libc_valloc(size);
}

void* pvalloc(std::size_t size) noexcept {
  countAlloc(kPvalloc);
  return __libc_pvalloc(size);
}

void free(void* p) noexcept {
  if (p != nullptr && inWatchedThread()) {
    g_frees.fetch_add(1UL, std::memory_order_relaxed);
  }
  __libc_free(p);
}

}  // extern "C"
