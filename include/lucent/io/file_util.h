// File helpers shared by readers and writers: bounded whole-file reads, zlib/gzip
// (de)compression with a size cap, and atomic output (temp file + rename).
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <vector>

#include <lucent/core/result.h>

namespace lucent::io {

// Reads a whole file; refuses files larger than maxBytes.
Result<std::vector<std::byte>> readFile(const std::filesystem::path& path, std::uint64_t maxBytes);

// True if the bytes start with the gzip magic number.
bool isGzip(std::span<const std::byte> data);

// Inflates gzip or zlib data (detected automatically). Fails with TooLarge once the output
// would exceed maxBytes, and with Truncated/InvalidFormat on corrupt input. `path` is only
// used in messages.
Result<std::vector<std::byte>> inflate(std::span<const std::byte> data,
                                       std::uint64_t maxBytes,
                                       const std::filesystem::path& path = {});

// Inflates at most maxOut bytes from the start of gzip/zlib data, tolerating a stream that is
// cut short: for sniffing a compressed file's header. Returns what could be decoded.
std::vector<std::byte> inflatePrefix(std::span<const std::byte> data, std::size_t maxOut);

enum class CompressFormat { Gzip, Zlib };
std::vector<std::byte> deflate(std::span<const std::byte> data, CompressFormat format);

// Writes to "<path>.tmp-<pid>" and renames onto path on commit(), so a reader of path never
// sees a half-written file. Destroying it without commit() removes the temporary file.
class AtomicFile {
public:
    static Result<AtomicFile> create(const std::filesystem::path& path);
    AtomicFile(AtomicFile&& other) noexcept;
    AtomicFile& operator=(AtomicFile&&) = delete;
    AtomicFile(const AtomicFile&) = delete;
    ~AtomicFile();

    std::ostream& stream() { return stream_; }
    void write(std::span<const std::byte> data);
    void write(const std::string& text);
    Result<void> commit();

private:
    AtomicFile() = default;
    std::filesystem::path path_;
    std::filesystem::path tempPath_;
    std::ofstream stream_;
    bool committed_ = false;
};

// Convenience: the whole content at once, atomically.
Result<void> writeFileAtomically(const std::filesystem::path& path, std::span<const std::byte> data);

// Byte-order helpers.
void swapBytesInPlace(std::span<std::byte> data, std::size_t elementSize);
constexpr bool hostIsLittleEndian() { return std::endian::native == std::endian::little; }

}  // namespace lucent::io
