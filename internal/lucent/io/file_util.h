// File helpers shared by readers and writers: bounded whole-file reads, zlib/gzip compression
// and atomic output (temp file + rename). Decompression is <lucent/io/inflate.h>.
#pragma once

#include <lucent/core/parallel.h>
#include <lucent/core/result.h>

#include <bit>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace lucent::io {

// Reads a whole file; refuses files larger than maxBytes.
Result<std::vector<std::byte>> readFile(const std::filesystem::path& path, std::uint64_t maxBytes);

// Reads exactly out.size() bytes of the file from byte `offset` into out with large preads on
// up to nThreads threads (0 = default), each writing, and so first touching, its own chunks of
// a freshly allocated buffer. Truncated when the file ends first. `progress` gets the fraction
// of out read so far, on the calling thread; false from it cancels (Cancelled).
Result<void> readFileInto(const std::filesystem::path& path,
                          std::uint64_t offset,
                          std::span<std::byte> out,
                          const ProgressFn& progress = {},
                          int nThreads = 0);

// A whole regular file, read-only, at most maxBytes: mapped into memory when it is large (no
// copy, no allocation: the pages are the page cache's), read into a buffer otherwise.
class FileBytes {
public:
    static Result<FileBytes> open(const std::filesystem::path& path, std::uint64_t maxBytes);
    FileBytes(FileBytes&& other) noexcept;
    FileBytes& operator=(FileBytes&&) = delete;
    FileBytes(const FileBytes&) = delete;
    ~FileBytes();
    std::span<const std::byte> bytes() const { return bytes_; }
    operator std::span<const std::byte>() const { return bytes_; }

private:
    FileBytes() = default;
    std::vector<std::byte> buffer_;
    void* map_ = nullptr;
    std::size_t mapBytes_ = 0;
    std::span<const std::byte> bytes_;
};

// Copies src into dst (of the same size) in chunks on up to nThreads threads. Pages of a
// FileBytes mapping that src lies in are released as they are copied (the page cache keeps
// them), so copying a mapped file's voxels into a new volume peaks at about the volume.
void copyBytes(std::span<std::byte> dst, std::span<const std::byte> src, int nThreads = 0);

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

// Byte-order helpers. The swap runs over chunks in parallel.
void swapBytesInPlace(std::span<std::byte> data, std::size_t elementSize);
constexpr bool hostIsLittleEndian() {
    return std::endian::native == std::endian::little;
}

}  // namespace lucent::io
