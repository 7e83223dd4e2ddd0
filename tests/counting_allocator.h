// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Include in exactly one file of a test program of its own: it replaces the C
// allocator of the whole process.
//
// Counts every call of the C allocator, through which operator new and Eigen's
// dynamic matrices (std::malloc) both allocate: malloc, calloc and realloc are
// replaced by counting forwards to glibc's own, as glibc allows for a program
// ("Replacing malloc" in its manual). Not under AddressSanitizer, which replaces
// them itself: the test is skipped there.
#include <atomic>
#include <cstddef>

#include "tests/under_asan.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

#if !defined(MPCAL_UNDER_ASAN)
#define MPCAL_COUNTS_ALLOCATIONS 1
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void __libc_free(void* p);

void* malloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
void free(void* p) { __libc_free(p); }
}
#endif
