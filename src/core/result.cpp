#include <lucent/core/check.h>
#include <lucent/core/result.h>

#include <cstdio>
#include <cstdlib>

namespace lucent {

const char* toString(ErrorCode code) {
    switch (code) {
        case ErrorCode::InvalidArgument:
            return "invalid argument";
        case ErrorCode::NotFound:
            return "not found";
        case ErrorCode::Io:
            return "I/O error";
        case ErrorCode::Truncated:
            return "truncated";
        case ErrorCode::InvalidFormat:
            return "invalid format";
        case ErrorCode::Unsupported:
            return "unsupported";
        case ErrorCode::TooLarge:
            return "too large";
        case ErrorCode::Internal:
            return "internal error";
        case ErrorCode::Cancelled:
            return "cancelled";
    }
    return "unknown error";
}

int exitCodeFor(ErrorCode code) {
    switch (code) {
        case ErrorCode::InvalidArgument:
            return 1;
        case ErrorCode::Unsupported:
            return 3;
        case ErrorCode::Internal:
            return 4;
        case ErrorCode::Cancelled:
            return 130;
        default:
            return 2;
    }
}

std::string Error::describe() const {
    std::string line;
    if (!path.empty())
        line = path.string() + ": ";
    line += message;
    if (byteOffset >= 0)
        line += " (at byte " + std::to_string(byteOffset) + ")";
    return line;
}

namespace detail {
void checkFailed(const char* expr, const char* file, int line) {
    std::fprintf(stderr, "lucent: internal check failed: %s at %s:%d\n", expr, file, line);
    std::abort();
}
}  // namespace detail

}  // namespace lucent
