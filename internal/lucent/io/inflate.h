// The one inflate of the readers (zlib, and libdeflate for whole streams of a known size): a
// streaming Inflater over bytes in memory or a file, and the bounded whole-stream helpers built on
// it. Output is always bounded by a byte count the caller gives (the size a header implies, or the
// memory limit), so a small stream that expands without end allocates nothing beyond it. Corruption
// is InvalidFormat and a stream cut short is Truncated, both naming the file.
#pragma once

#include <lucent/core/parallel.h>
#include <lucent/core/result.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace lucent::io {

enum class DeflateWrapper {
    GzipOrZlib,  // detected from the header; concatenated gzip members continue the stream
    Raw,         // no header or checksum (DICOM Deflated Explicit VR Little Endian, PS3.5 A.5)
};

class Inflater {
public:
    // Inflates `compressed`, which must outlive the Inflater. `path` names it in messages.
    static Result<Inflater> fromMemory(std::span<const std::byte> compressed,
                                       DeflateWrapper wrapper,
                                       const std::filesystem::path& path);
    // Inflates the file from byte `offset` on, reading it in 128 KiB chunks.
    static Result<Inflater> fromFile(const std::filesystem::path& path,
                                     std::uint64_t offset,
                                     DeflateWrapper wrapper);
    Inflater(Inflater&&) noexcept;
    Inflater& operator=(Inflater&&) noexcept;
    ~Inflater();

    // Fills `out` and returns how many bytes it wrote: fewer than out.size() only when the
    // stream ended (ended()) or its input ran out first (truncated()). InvalidFormat on
    // corrupt data (a bad checksum included).
    Result<std::size_t> read(std::span<std::byte> out);
    // The last stream ended, checksum verified; nothing more will come.
    bool ended() const;
    // The input ran out before the stream ended.
    bool truncated() const;
    // A gzip member ended exactly where the last read stopped, and another one follows.
    bool betweenMembers() const;
    // Bytes produced so far (also those of a read that then failed).
    std::uint64_t produced() const;
    const std::filesystem::path& path() const;

private:
    struct State;
    explicit Inflater(std::unique_ptr<State> state);
    std::unique_ptr<State> state_;
};

// The whole stream, refused (TooLarge) once it would exceed maxBytes, Truncated when it ends
// early. The buffer grows as output arrives: a stream claiming gigabytes allocates little.
Result<std::vector<std::byte>> inflateAll(std::span<const std::byte> compressed,
                                          std::uint64_t maxBytes,
                                          const std::filesystem::path& path,
                                          DeflateWrapper wrapper = DeflateWrapper::GzipOrZlib);
// The same from an Inflater already open (e.g. on a file), into a std::string.
Result<std::string> inflateAllToString(Inflater& inflater,
                                       std::uint64_t maxBytes,
                                       const std::string& what);

// At most maxBytes from the start of the stream (a header, or the first volume of a 4D
// file). A stream that ends or is cut short before is not an error here: the caller checks
// the size it got. With `progress`, output comes in 4 MiB steps reported as a fraction of
// maxBytes; false from it cancels (Cancelled).
Result<std::vector<std::byte>> inflatePrefix(std::span<const std::byte> compressed,
                                             std::uint64_t maxBytes,
                                             const std::filesystem::path& path,
                                             const ProgressFn& progress = {});

// Exactly out.size() bytes (Truncated if the stream holds fewer); nothing beyond is
// produced. Returns true if the stream continues past them. A zlib stream, or a gzip member
// whose trailer (ISIZE) gives out.size(), is inflated whole by libdeflate (2-3x zlib's
// speed); anything else, and every error, goes through the streaming Inflater, which
// verifies the gzip trailer when the stream ends at out.size(). With `progress`, the fraction
// of out written so far; false from it cancels (Cancelled).
Result<bool> inflateInto(std::span<const std::byte> compressed,
                         std::span<std::byte> out,
                         const std::filesystem::path& path,
                         const ProgressFn& progress = {});

// For sniffing a file's format from its first bytes (which cut the stream short): whatever
// decodes into at most maxBytes, errors ignored.
std::vector<std::byte> inflateForSniffing(std::span<const std::byte> head, std::size_t maxBytes);

}  // namespace lucent::io
