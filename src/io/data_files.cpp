#include "data_files.h"

#include <lucent/io/file_util.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <system_error>

#include "header_tokens.h"

namespace lucent::io::detail {

namespace fs = std::filesystem;

namespace {

// Refuses a data file that is absolute or, once "..", "." and symbolic links are resolved,
// not inside the header's folder.
Result<void> checkInsideFolder(std::string_view name,
                               const fs::path& resolved,
                               const DataFileRules& rules) {
    auto refuse = [&] {
        return makeError(ErrorCode::InvalidFormat,
                         "data file " + showValue(name) +
                             " is outside the header's folder; pass --allow-external-data to "
                             "read it",
                         rules.headerPath);
    };
    if (fs::path(std::string(name)).is_absolute())
        return refuse();
    std::error_code ec;
    const fs::path base =
        fs::weakly_canonical(rules.baseDir.empty() ? fs::path(".") : rules.baseDir, ec);
    if (ec)
        return refuse();
    const fs::path target = fs::weakly_canonical(resolved, ec);
    if (ec)
        return refuse();
    const fs::path relative = target.lexically_relative(base);
    if (relative.empty() || *relative.begin() == ".." || relative == ".")
        return refuse();
    return {};
}

}  // namespace

Result<fs::path> resolveDataFile(std::string_view name, const DataFileRules& rules) {
    name = trim(name);
    if (name.empty())
        return makeError(ErrorCode::InvalidFormat, "empty data file name", rules.headerPath);
    if (name.find('\0') != std::string_view::npos) {
        return makeError(ErrorCode::InvalidFormat, "data file name holds a NUL byte",
                         rules.headerPath);
    }
    if (rules.confined) {
        if (name.find_first_of("/\\") != std::string_view::npos || name == "." || name == "..") {
            return makeError(ErrorCode::InvalidArgument,
                             "data file " + showValue(name) +
                                 " is outside the header's folder (not allowed here)",
                             rules.headerPath);
        }
        return rules.baseDir / fs::path(std::string(name));
    }
    fs::path p{std::string(name)};
    const fs::path resolved = p.is_absolute() ? p : rules.baseDir / p;
    if (!rules.allowExternal)
        LUCENT_TRY(checkInsideFolder(name, resolved, rules));
    return resolved;
}

Result<std::uint64_t> dataFileSize(const fs::path& file, const DataFileRules& rules) {
    std::error_code ec;
    const auto status = fs::status(file, ec);
    const std::string header = rules.headerPath.filename().string();
    if (ec || !fs::exists(status)) {
        return makeError(ErrorCode::NotFound, "data file named in " + header + " does not exist",
                         file);
    }
    if (!fs::is_regular_file(status)) {
        return makeError(ErrorCode::InvalidFormat,
                         "data file named in " + header + " is not a regular file", file);
    }
    const auto size = fs::file_size(file, ec);
    if (ec)
        return makeError(ErrorCode::Io, "cannot read file size: " + ec.message(), file);
    return static_cast<std::uint64_t>(size);
}

Result<void> checkAvailable(std::uint64_t needed,
                            std::uint64_t available,
                            bool compressed,
                            const fs::path& path) {
    // deflate's best case is 1032:1; allow a little for headers of several streams.
    constexpr std::uint64_t kMaxRatio = 1032;
    if (compressed) {
        if (available < (needed - std::min<std::uint64_t>(needed, 1 << 16)) / kMaxRatio) {
            return makeError(ErrorCode::Truncated,
                             std::to_string(available) +
                                 " bytes of compressed data cannot hold the " +
                                 std::to_string(needed) + " bytes the header promises",
                             path);
        }
    } else if (available < needed) {
        return makeError(ErrorCode::Truncated,
                         "holds " + std::to_string(available) + " data bytes, expected " +
                             std::to_string(needed),
                         path);
    }
    return {};
}

Result<FileBytes> readDataFile(const fs::path& file,
                               std::uint64_t maxBytes,
                               const DataFileRules& rules) {
    LUCENT_TRY(dataFileSize(file, rules));
    return FileBytes::open(file, maxBytes);
}

std::size_t maxDataFiles(const Vec3i& dims) {
    constexpr std::uint64_t kMax = 1u << 16;
    std::uint64_t count = 1;
    for (std::int64_t d : {dims.x, dims.y, dims.z}) {
        if (d <= 0)
            return 0;
        count = std::min<std::uint64_t>(
            kMax, count * std::min<std::uint64_t>(kMax, static_cast<std::uint64_t>(d)));
    }
    return static_cast<std::size_t>(count);
}

Result<std::vector<std::string>> expandFilePattern(std::string_view pattern,
                                                   std::int64_t first,
                                                   std::int64_t last,
                                                   std::int64_t step,
                                                   std::size_t maxCount,
                                                   const fs::path& headerPath) {
    auto bad = [&](const std::string& why) {
        return makeError(ErrorCode::InvalidFormat,
                         "data file pattern " + showValue(pattern) + ": " + why, headerPath);
    };
    // Split into prefix, one integer conversion (rebuilt by us, so snprintf is safe), suffix.
    std::string prefix, suffix, spec;
    bool seen = false;
    for (std::size_t i = 0; i < pattern.size(); ++i) {
        std::string& text = seen ? suffix : prefix;
        if (pattern[i] != '%') {
            text += pattern[i];
            continue;
        }
        if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
            text += '%';
            ++i;
            continue;
        }
        if (seen)
            return bad("more than one % conversion");
        std::size_t j = i + 1;
        std::string flags;
        while (j < pattern.size() &&
               std::string_view("-+ 0").find(pattern[j]) != std::string_view::npos) {
            flags += pattern[j++];
        }
        std::string width;
        while (j < pattern.size() && pattern[j] >= '0' && pattern[j] <= '9') width += pattern[j++];
        if (width.size() > 2)
            return bad("field width too large");
        while (j < pattern.size() && (pattern[j] == 'l' || pattern[j] == 'h')) ++j;
        if (j >= pattern.size() ||
            std::string_view("diu").find(pattern[j]) == std::string_view::npos) {
            return bad("expected an integer conversion such as %d or %03d");
        }
        spec = "%" + flags + width + "lld";
        seen = true;
        i = j;
    }
    if (!seen)
        return bad("no %d conversion");
    if (step == 0)
        return bad("step is zero");
    std::int64_t span = 0;
    if (__builtin_sub_overflow(last, first, &span) || (span != 0 && (span < 0) != (step < 0))) {
        return bad("range " + std::to_string(first) + ".." + std::to_string(last) +
                   " does not follow step " + std::to_string(step));
    }
    const std::uint64_t count =
        static_cast<std::uint64_t>(span / step) + 1;  // same signs, so the quotient is >= 0
    if (count > maxCount) {
        return bad("names " + std::to_string(count) + " files, expected at most " +
                   std::to_string(maxCount));
    }
    std::vector<std::string> names;
    names.reserve(static_cast<std::size_t>(count));
    for (std::uint64_t n = 0; n < count; ++n) {
        const auto index = static_cast<long long>(first + static_cast<std::int64_t>(n) * step);
        std::array<char, 128> buf{};
        std::snprintf(buf.data(), buf.size(), spec.c_str(), index);
        names.push_back(prefix + buf.data() + suffix);
    }
    return names;
}

Result<std::span<const std::byte>> dataSlice(std::span<const std::byte> content,
                                             std::int64_t skip,
                                             std::uint64_t wanted,
                                             const fs::path& file) {
    if (skip < -1) {
        return makeError(ErrorCode::InvalidFormat,
                         "byte skip " + std::to_string(skip) + " must be -1 or more", file);
    }
    if (skip == -1) {
        if (content.size() < wanted) {
            return makeError(ErrorCode::Truncated,
                             "holds " + std::to_string(content.size()) + " data bytes, expected " +
                                 std::to_string(wanted),
                             file);
        }
        return content.subspan(content.size() - wanted);
    }
    const auto skipBytes = static_cast<std::uint64_t>(skip);
    if (skipBytes > content.size() || content.size() - skipBytes < wanted) {
        const std::uint64_t have = skipBytes > content.size() ? 0 : content.size() - skipBytes;
        return makeError(
            ErrorCode::Truncated,
            "holds " + std::to_string(have) + " data bytes" +
                (skip > 0 ? " after skipping " + std::to_string(skip) : std::string()) +
                ", expected " + std::to_string(wanted),
            file);
    }
    return content.subspan(static_cast<std::size_t>(skipBytes), static_cast<std::size_t>(wanted));
}

}  // namespace lucent::io::detail
