// What every example does with a failed Result: print the library's one line ("file: problem")
// and exit with the code `lucent` itself would use for it.
#pragma once

#include <lucent/core/result.h>

#include <cstdio>
#include <cstdlib>
#include <type_traits>
#include <utility>

template <typename T>
T orExit(lucent::Result<T> result) {
    if (!result) {
        std::fprintf(stderr, "%s\n", result.error().describe().c_str());
        std::exit(lucent::exitCodeFor(result.error().code));
    }
    if constexpr (!std::is_void_v<T>)
        return std::move(result).value();
}
