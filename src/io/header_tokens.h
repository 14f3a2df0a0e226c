// Tokens of the text-header formats (NRRD "field: value", MetaImage "Key = Value"): trimming,
// words, case-insensitive names, whole-token numbers, and values quoted in messages.
#pragma once

#include <lucent/core/result.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lucent::io::detail {

std::string_view trim(std::string_view s);
std::vector<std::string_view> splitWords(std::string_view s);
std::string toLower(std::string_view s);
bool equalsIgnoreCase(std::string_view a, std::string_view b);
// The whole token must be a number; "nan", "inf" are accepted (the caller decides).
std::optional<double> parseDouble(std::string_view token);
std::optional<std::int64_t> parseInt(std::string_view token);
// Every word must be a number; nullopt otherwise.
std::optional<std::vector<double>> parseDoubles(std::string_view s);
std::optional<std::vector<std::int64_t>> parseInts(std::string_view s);
// %.17g: enough digits for an exact double round trip.
std::string formatDouble(double v);
// A header value quoted in a message, shortened to a readable length.
std::string showValue(std::string_view s);

// The error with its path set (errors from volume helpers carry none).
Error withPath(Error e, const std::filesystem::path& path);
// The same for a Result, so a call can go straight into LUCENT_TRY / LUCENT_ASSIGN_OR_RETURN.
template <class T>
Result<T> withPath(Result<T> r, const std::filesystem::path& path) {
    if (!r)
        return withPath(std::move(r).error(), path);
    return r;
}

}  // namespace lucent::io::detail
