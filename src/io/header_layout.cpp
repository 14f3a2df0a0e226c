#include "header_layout.h"

#include <algorithm>

#include "header_tokens.h"

namespace lucent::io::detail {

namespace fs = std::filesystem;

Result<std::vector<std::int64_t>> parseAxisSizes(std::string_view text,
                                                 std::size_t count,
                                                 bool exact,
                                                 const std::string& label,
                                                 const fs::path& path) {
    auto sizes = parseInts(text);
    if (!sizes || sizes->size() < count || (exact && sizes->size() != count)) {
        return makeError(
            ErrorCode::InvalidFormat,
            label + " " + showValue(text) + ", expected " + std::to_string(count) + " integers",
            path);
    }
    for (std::size_t a = 0; a < count; ++a) {
        if ((*sizes)[a] <= 0) {
            return makeError(ErrorCode::InvalidFormat,
                             label + " " + showValue(text) + " must all be positive", path);
        }
    }
    return std::move(sizes).value();
}

void dropTrailingUnitAxes(std::vector<std::size_t>& axes, const std::vector<std::int64_t>& sizes) {
    while (axes.size() > 3 && sizes[axes.back()] == 1) axes.pop_back();
}

Result<DataFileSizes> measureDataFiles(const std::vector<std::string>& names,
                                       const DataFileRules& rules) {
    DataFileSizes sizes;
    for (const std::string& name : names) {
        LUCENT_ASSIGN_OR_RETURN(const fs::path file, resolveDataFile(name, rules));
        LUCENT_ASSIGN_OR_RETURN(const std::uint64_t size, dataFileSize(file, rules));
        sizes.total += size;
        sizes.largest = std::max(sizes.largest, size);
    }
    return sizes;
}

Result<void> readDataFilesInto(const std::vector<std::string>& names,
                               const DataFileRules& rules,
                               std::uint64_t maxFileBytes,
                               std::span<std::byte> out,
                               const DecodeDataFile& decode) {
    if (out.size() % names.size() != 0) {
        return makeError(ErrorCode::InvalidFormat,
                         std::to_string(names.size()) + " data files cannot hold " +
                             std::to_string(out.size()) + " bytes evenly",
                         rules.headerPath);
    }
    const std::size_t perFile = out.size() / names.size();
    for (std::size_t f = 0; f < names.size(); ++f) {
        LUCENT_ASSIGN_OR_RETURN(const fs::path file, resolveDataFile(names[f], rules));
        LUCENT_ASSIGN_OR_RETURN(const auto content, readDataFile(file, maxFileBytes, rules));
        LUCENT_TRY(decode(content, out.subspan(f * perFile, perFile), file));
    }
    return {};
}

}  // namespace lucent::io::detail
