// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// MPCAL_UNDER_ASAN is defined (1) when this translation unit is built with
// AddressSanitizer (the `asan` preset), which slows a process ~20 times, replaces the
// C allocator and reserves terabytes of address space.

#if defined(__SANITIZE_ADDRESS__)  // GCC
#define MPCAL_UNDER_ASAN 1
#elif defined(__has_feature)  // clang
#if __has_feature(address_sanitizer)
#define MPCAL_UNDER_ASAN 1
#endif
#endif
