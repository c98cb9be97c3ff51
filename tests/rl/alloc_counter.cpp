#include "alloc_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

// Sanitizers that own malloc: interposing it would hide allocations from them.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SSLRL_SANITIZER_MALLOC 1
#elif defined(__has_feature)  // clang says it with __has_feature, not GCC's macros
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define SSLRL_SANITIZER_MALLOC 1
#endif
#endif

namespace {
std::atomic<std::uint64_t> g_allocations{0};
}

namespace sslrl::rl::testing {
std::uint64_t allocations() {
  return g_allocations.load(std::memory_order_relaxed);
}
#if defined(SSLRL_SANITIZER_MALLOC)
bool malloc_counted() {
  return false;
}
#else
bool malloc_counted() {
  return true;
}
#endif
}  // namespace sslrl::rl::testing

#if !defined(SSLRL_SANITIZER_MALLOC)
// glibc exports its allocator as __libc_malloc; a malloc defined in the executable takes
// precedence over libc's, and memory from __libc_malloc is freed by libc's free as usual.
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
#endif

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
#if defined(SSLRL_SANITIZER_MALLOC)
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
#else
  if (void* p = __libc_malloc(size == 0 ? 1 : size)) return p;
#endif
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
