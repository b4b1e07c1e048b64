#pragma once
// Counts heap allocations in a test executable: replaces malloc, calloc and realloc
// (which operator new and SUNDIALS use) by counting wrappers around glibc's. Include
// it in exactly one file of an executable; not with AddressSanitizer, which replaces
// them too. Set g_counting to count; `break OnCountedAllocation` in a debugger shows
// who allocates.
#include <atomic>
#include <cstddef>

extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
}

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
double* volatile g_escape = nullptr;  // keeps a probe allocation from being elided
extern "C" __attribute__((noinline)) void OnCountedAllocation() { asm volatile(""); }
void Count() {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    OnCountedAllocation();
  }
}
}  // namespace

extern "C" {
void* malloc(size_t n) {
  Count();
  return __libc_malloc(n);
}
void* calloc(size_t n, size_t m) {
  Count();
  return __libc_calloc(n, m);
}
void* realloc(void* p, size_t n) {
  Count();
  return __libc_realloc(p, n);
}
}
