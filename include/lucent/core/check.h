// Invariant checks (pbrt style). LUCENT_CHECK is always on and aborts with file:line;
// LUCENT_DCHECK only in debug builds. They guard bugs, never user input: input errors are
// reported through Result.
#pragma once

namespace lucent::detail {
[[noreturn]] void checkFailed(const char* expr, const char* file, int line);
}

#define LUCENT_CHECK(cond)                                            \
    do {                                                              \
        if (!(cond))                                                  \
            ::lucent::detail::checkFailed(#cond, __FILE__, __LINE__); \
    } while (false)

#ifdef NDEBUG
#define LUCENT_DCHECK(cond) \
    do {                    \
    } while (false)
#else
#define LUCENT_DCHECK(cond) LUCENT_CHECK(cond)
#endif
