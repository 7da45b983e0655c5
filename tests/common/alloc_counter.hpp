// Counts heap allocations made by the calling thread inside a region, by interposing glibc's
// allocator entry points (forwarding to __libc_malloc & co., so the rest of the test program is
// unaffected). Under sanitizers, which own malloc themselves, counting is off
// (FORCELAB_COUNT_MALLOC 0). Exactly one source file of a test program defines the interposers:
//   #define FORCELAB_DEFINE_MALLOC_HOOKS
//   #include "common/alloc_counter.hpp"
// the others include the header plainly and use countAllocations().
#pragma once

#include <cstddef>
#include <cstdlib>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define FORCELAB_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define FORCELAB_COUNT_MALLOC 0
#endif
#endif
#if !defined(FORCELAB_COUNT_MALLOC) && defined(__GLIBC__)
#define FORCELAB_COUNT_MALLOC 1
#endif
#ifndef FORCELAB_COUNT_MALLOC
#define FORCELAB_COUNT_MALLOC 0
#endif

#if FORCELAB_COUNT_MALLOC
// Trivial thread_local in the executable: static TLS, no allocation to reach it.
inline thread_local bool g_counting = false;
inline thread_local long g_allocations = 0;

#ifdef FORCELAB_DEFINE_MALLOC_HOOKS
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t n) {
  if (g_counting) ++g_allocations;
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t s) {
  if (g_counting) ++g_allocations;
  return __libc_calloc(n, s);
}
void* realloc(void* p, std::size_t n) {
  if (g_counting) ++g_allocations;
  return __libc_realloc(p, n);
}
}
#endif  // FORCELAB_DEFINE_MALLOC_HOOKS
#endif

namespace forcelab::testing {
/// Allocations the calling thread made while `f` ran (always 0 when counting is off).
template <class F>
long countAllocations(F&& f) {
#if FORCELAB_COUNT_MALLOC
  g_allocations = 0;
  g_counting = true;
  f();
  g_counting = false;
  return g_allocations;
#else
  f();
  return 0;
#endif
}
}  // namespace forcelab::testing
