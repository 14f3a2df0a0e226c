// The layout skeleton NRRD and MetaImage share: the axis sizes, which of them are the volume's
// (trailing size-1 axes dropped), the detached data files (sizes checked before anything is
// read) and reading them one after the other into the sample buffer.
#pragma once

#include <lucent/core/result.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "data_files.h"

namespace lucent::io::detail {

// `count` positive integers from a sizes field (NRRD "sizes", MetaImage "DimSize"); `exact`:
// no more than `count` either. `label` starts the messages ("sizes", "DimSize =").
Result<std::vector<std::int64_t>> parseAxisSizes(std::string_view text,
                                                 std::size_t count,
                                                 bool exact,
                                                 const std::string& label,
                                                 const std::filesystem::path& path);

// Drops trailing axes of size 1 beyond the third (a single time point carries no data).
void dropTrailingUnitAxes(std::vector<std::size_t>& axes, const std::vector<std::int64_t>& sizes);

// What the detached data files hold in all, and the largest (held in memory while read).
struct DataFileSizes {
    std::uint64_t total = 0;
    std::uint64_t largest = 0;
};
// Resolves every name (the external-data check included) and sizes its file, before any is
// read: NotFound / InvalidFormat name the file and the header.
Result<DataFileSizes> measureDataFiles(const std::vector<std::string>& names,
                                       const DataFileRules& rules);

// Splits `out` evenly over the named files and decodes each file's content into its part
// with `decode(content, part, file)`. Each file is read whole (at most maxFileBytes) and
// released before the next.
using DecodeDataFile = std::function<Result<void>(
    std::span<const std::byte>, std::span<std::byte>, const std::filesystem::path&)>;
Result<void> readDataFilesInto(const std::vector<std::string>& names,
                               const DataFileRules& rules,
                               std::uint64_t maxFileBytes,
                               std::span<std::byte> out,
                               const DecodeDataFile& decode);

}  // namespace lucent::io::detail
