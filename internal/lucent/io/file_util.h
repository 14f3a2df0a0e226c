// File helpers shared by readers and writers: bounded whole-file reads, zlib/gzip compression
// and atomic output (temp file + rename). Decompression is <lucent/io/inflate.h>.
#pragma once

#include <lucent/core/result.h>

#include <bit>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <vector>

namespace lucent::io {

// Reads a whole file; refuses files larger than maxBytes.
Result<std::vector<std::byte>> readFile(const std::filesystem::path& path, std::uint64_t maxBytes);

// True if the bytes start with the gzip magic number.
bool isGzip(std::span<const std::byte> data);

enum class CompressFormat { Gzip, Zlib };
std::vector<std::byte> deflate(std::span<const std::byte> data, CompressFormat format);

// Writes to "<path>.tmp-<pid>" and renames onto path on commit(), so a reader of path never
// sees a half-written file. Destroying it without commit() removes the temporary file (and a
// SIGINT/SIGTERM handler calling removeTemporaries() does too).
// Outputs that are not regular files are never replaced: a character device (/dev/null,
// /dev/full) or a FIFO with a reader is written directly, without a temporary or rename; a
// FIFO without a reader, a folder, a block device or a socket is refused. Every write, fsync
// and close is checked, so a full disk is an error ("No space left on device").
class AtomicFile {
public:
    static Result<AtomicFile> create(const std::filesystem::path& path);
    AtomicFile(AtomicFile&& other) noexcept;
    AtomicFile& operator=(AtomicFile&&) = delete;
    AtomicFile(const AtomicFile&) = delete;
    ~AtomicFile();

    void write(std::span<const std::byte> data);
    void write(const std::string& text);
    // Flushes to disk and closes: every error of the writes so far is reported here.
    Result<void> finish();
    // finish(), then renames the temporary onto the path.
    Result<void> commit();
    // True when the output is a device or FIFO written in place (no temporary).
    bool direct() const { return direct_; }

private:
    AtomicFile() = default;
    Error ioError(const std::string& what, int error) const;
    std::filesystem::path path_;
    std::filesystem::path tempPath_;
    int fd_ = -1;
    int slot_ = -1;
    int errno_ = 0;  // the first failed write's errno
    bool direct_ = false;
    bool finished_ = false;
    bool committed_ = false;
};

// Convenience: the whole content at once, atomically.
Result<void> writeFileAtomically(const std::filesystem::path& path,
                                 std::span<const std::byte> data);

// Byte-order helpers.
void swapBytesInPlace(std::span<std::byte> data, std::size_t elementSize);
constexpr bool hostIsLittleEndian() {
    return std::endian::native == std::endian::little;
}

}  // namespace lucent::io
