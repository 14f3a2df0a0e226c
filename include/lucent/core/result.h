// Result<T> and Error: expected failures in library code (bad files, unsupported features,
// out-of-range parameters). The surface mirrors std::expected so it can be swapped at C++23.
#pragma once

#include <lucent/core/check.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace lucent {

enum class ErrorCode {
    InvalidArgument,  // the caller passed a value outside its documented range (usage error)
    NotFound,         // a file or directory does not exist
    Io,               // the operating system refused a read or write
    Truncated,        // the file ends before the data its header promises
    InvalidFormat,    // the content is not what the format requires
    Unsupported,      // a valid file that uses a feature Lucent does not implement yet
    TooLarge,         // the data would exceed the configured memory limit
    Cancelled,        // the caller's progress callback asked to stop (not a failure of the input)
    Internal,         // a bug: an invariant did not hold
};

const char* toString(ErrorCode code);

// Process exit code for an error, as DESIGN.md's CLI contract says:
// 1 usage, 2 unreadable or invalid input, 3 unsupported feature, 4 internal error; 130 for a
// cancelled run, as a shell reports an interrupted command.
int exitCodeFor(ErrorCode code);

struct Error {
    ErrorCode code = ErrorCode::Internal;
    std::string message;
    std::filesystem::path path;    // the file the problem is in, if any
    std::int64_t byteOffset = -1;  // where in that file, if known

    // "path: message" (with the offset when known): the one line the CLI prints.
    std::string describe() const;
};

inline Error makeError(ErrorCode code,
                       std::string message,
                       std::filesystem::path path = {},
                       std::int64_t byteOffset = -1) {
    return Error{code, std::move(message), std::move(path), byteOffset};
}

// Wraps an Error so `return unexpected(err);` reads like std::expected.
struct Unexpected {
    Error error;
};
inline Unexpected unexpected(Error e) {
    return Unexpected{std::move(e)};
}

template <class T>
class [[nodiscard]] Result {
public:
    Result(T value) : state_(std::in_place_index<0>, std::move(value)) {}
    Result(Error error) : state_(std::in_place_index<1>, std::move(error)) {}
    Result(Unexpected u) : state_(std::in_place_index<1>, std::move(u.error)) {}

    bool has_value() const { return state_.index() == 0; }
    explicit operator bool() const { return has_value(); }

    T& value() & {
        LUCENT_CHECK(has_value());
        return std::get<0>(state_);
    }
    const T& value() const& {
        LUCENT_CHECK(has_value());
        return std::get<0>(state_);
    }
    T&& value() && {
        LUCENT_CHECK(has_value());
        return std::get<0>(std::move(state_));
    }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }

    const Error& error() const& {
        LUCENT_CHECK(!has_value());
        return std::get<1>(state_);
    }
    Error&& error() && {
        LUCENT_CHECK(!has_value());
        return std::get<1>(std::move(state_));
    }

private:
    std::variant<T, Error> state_;
};

template <>
class [[nodiscard]] Result<void> {
public:
    Result() = default;
    Result(Error error) : error_(std::move(error)) {}
    Result(Unexpected u) : error_(std::move(u.error)) {}

    bool has_value() const { return !error_.has_value(); }
    explicit operator bool() const { return has_value(); }
    const Error& error() const {
        LUCENT_CHECK(error_.has_value());
        return *error_;
    }

private:
    std::optional<Error> error_;
};

}  // namespace lucent

// Propagates the error of a Result-returning expression; otherwise yields nothing.
#define LUCENT_TRY(expr)                                                      \
    do {                                                                      \
        auto lucentTryResult_ = (expr);                                       \
        if (!lucentTryResult_) {                                              \
            return ::lucent::unexpected(std::move(lucentTryResult_).error()); \
        }                                                                     \
    } while (false)

#define LUCENT_CONCAT_INNER_(a, b) a##b
#define LUCENT_CONCAT_(a, b) LUCENT_CONCAT_INNER_(a, b)

// `LUCENT_ASSIGN_OR_RETURN(auto volume, readVolume(path));` declares (or assigns) `volume`
// from a Result's value, or returns its error from the enclosing function.
#define LUCENT_ASSIGN_OR_RETURN(lhs, expr) \
    LUCENT_ASSIGN_OR_RETURN_IMPL_(LUCENT_CONCAT_(lucentAssignResult_, __LINE__), lhs, expr)
#define LUCENT_ASSIGN_OR_RETURN_IMPL_(result, lhs, expr)        \
    auto result = (expr);                                       \
    if (!result) {                                              \
        return ::lucent::unexpected(std::move(result).error()); \
    }                                                           \
    lhs = std::move(result).value()
