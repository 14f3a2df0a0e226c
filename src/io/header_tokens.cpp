#include "header_tokens.h"

#include <array>
#include <charconv>
#include <cstdio>
#include <limits>
#include <system_error>

namespace lucent::io::detail {

namespace fs = std::filesystem;

namespace {
bool isSpace(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}
}  // namespace

std::string_view trim(std::string_view s) {
    while (!s.empty() && isSpace(s.front())) s.remove_prefix(1);
    while (!s.empty() && isSpace(s.back())) s.remove_suffix(1);
    return s;
}

std::vector<std::string_view> splitWords(std::string_view s) {
    std::vector<std::string_view> words;
    std::size_t i = 0;
    while (i < s.size()) {
        while (i < s.size() && isSpace(s[i])) ++i;
        const std::size_t start = i;
        while (i < s.size() && !isSpace(s[i])) ++i;
        if (i > start)
            words.push_back(s.substr(start, i - start));
    }
    return words;
}

std::string toLower(std::string_view s) {
    std::string out(s);
    for (char& c : out) {
        if (c >= 'A' && c <= 'Z')
            c = static_cast<char>(c - 'A' + 'a');
    }
    return out;
}

bool equalsIgnoreCase(std::string_view a, std::string_view b) {
    return a.size() == b.size() && toLower(a) == toLower(b);
}

std::optional<double> parseDouble(std::string_view token) {
    token = trim(token);
    if (!token.empty() && token.front() == '+')
        token.remove_prefix(1);
    if (token.empty())
        return std::nullopt;
    double v = 0;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (ec == std::errc::result_out_of_range) {
        // Overflow or underflow: infinite (rejected later by the callers) or zero.
        const bool negative = token.front() == '-';
        const std::size_t e = token.find_first_of("eE");
        const bool tiny =
            e != std::string_view::npos && e + 1 < token.size() && token[e + 1] == '-';
        const double magnitude = tiny ? 0.0 : std::numeric_limits<double>::infinity();
        return negative ? -magnitude : magnitude;
    }
    if (ec != std::errc() || ptr != token.data() + token.size())
        return std::nullopt;
    return v;
}

std::optional<std::int64_t> parseInt(std::string_view token) {
    token = trim(token);
    if (!token.empty() && token.front() == '+')
        token.remove_prefix(1);
    if (token.empty())
        return std::nullopt;
    std::int64_t v = 0;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (ec != std::errc() || ptr != token.data() + token.size())
        return std::nullopt;
    return v;
}

std::optional<std::vector<double>> parseDoubles(std::string_view s) {
    std::vector<double> values;
    for (std::string_view w : splitWords(s)) {
        auto v = parseDouble(w);
        if (!v)
            return std::nullopt;
        values.push_back(*v);
    }
    return values;
}

std::optional<std::vector<std::int64_t>> parseInts(std::string_view s) {
    std::vector<std::int64_t> values;
    for (std::string_view w : splitWords(s)) {
        auto v = parseInt(w);
        if (!v)
            return std::nullopt;
        values.push_back(*v);
    }
    return values;
}

std::string formatDouble(double v) {
    if (v == 0)
        return "0";  // also turns -0 into 0
    std::array<char, 40> buf{};
    std::snprintf(buf.data(), buf.size(), "%.17g", v);
    return buf.data();
}

std::string showValue(std::string_view s) {
    constexpr std::size_t kMax = 60;
    std::string out = "\"";
    for (char c : s.substr(0, kMax)) out += (c >= 32 && c < 127) ? c : '?';
    if (s.size() > kMax)
        out += "...";
    out += "\"";
    return out;
}

Error withPath(Error e, const fs::path& path) {
    if (e.path.empty())
        e.path = path;
    return e;
}

}  // namespace lucent::io::detail
