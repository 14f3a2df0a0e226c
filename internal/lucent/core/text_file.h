// Bounded reads of small text inputs (transfer-function, scene and curve JSON): a size cap,
// and only regular files, so /dev/zero, /dev/urandom or a FIFO can neither exhaust memory nor
// block the program. And the strict JSON rules every JSON input follows.
#pragma once

#include <lucent/core/result.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace lucent {

// Every JSON/text input Lucent reads is at most this large.
inline constexpr std::uint64_t kMaxTextFileBytes = std::uint64_t(16) << 20;

// Reads the whole file. `what` names the input in messages ("transfer function file").
// Errors (all naming the path): NotFound when it does not exist; InvalidFormat when it is a
// folder, a device, a FIFO or a socket (it is opened without blocking, then checked with fstat);
// TooLarge above maxBytes; Io when the system refuses the read.
Result<std::string> readTextFile(const std::filesystem::path& path,
                                 const std::string& what,
                                 std::uint64_t maxBytes = kMaxTextFileBytes);

// Strict JSON: one value and nothing after it but white space, no key twice in one object,
// nesting at most kMaxJsonDepth deep. The error (InvalidFormat, naming `source`) says what is
// wrong ("duplicate key \"color\"", or the parser's line and column).
inline constexpr int kMaxJsonDepth = 64;
Result<void> checkJsonText(std::string_view text, const std::filesystem::path& source);

// readTextFile + checkJsonText.
Result<std::string> readJsonFile(const std::filesystem::path& path,
                                 const std::string& what,
                                 std::uint64_t maxBytes = kMaxTextFileBytes);

}  // namespace lucent
