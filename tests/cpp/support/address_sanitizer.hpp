#ifndef OPENRAL_TESTS__ADDRESS_SANITIZER_HPP_
#define OPENRAL_TESTS__ADDRESS_SANITIZER_HPP_

// OPENRAL_UNDER_ASAN is 1 when AddressSanitizer owns malloc (GCC or clang), so a test that
// interposes the allocator must leave it alone.

#if defined(__SANITIZE_ADDRESS__)
#define OPENRAL_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define OPENRAL_UNDER_ASAN 1
#endif
#endif
#ifndef OPENRAL_UNDER_ASAN
#define OPENRAL_UNDER_ASAN 0
#endif

#endif  // OPENRAL_TESTS__ADDRESS_SANITIZER_HPP_
