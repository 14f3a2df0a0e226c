#include <fcntl.h>
#include <lucent/io/file_util.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <optional>
#include <system_error>
#include <thread>

namespace lucent::io {

namespace fs = std::filesystem;

Result<std::vector<std::byte>> readFile(const fs::path& path, std::uint64_t maxBytes) {
    std::error_code ec;
    if (!fs::exists(path, ec))
        return makeError(ErrorCode::NotFound, "file does not exist", path);
    if (fs::is_directory(path, ec))
        return makeError(ErrorCode::InvalidFormat, "is a directory, expected a file", path);
    const auto size = fs::file_size(path, ec);
    if (ec)
        return makeError(ErrorCode::Io, "cannot read file size: " + ec.message(), path);
    if (size > maxBytes) {
        return makeError(ErrorCode::TooLarge,
                         "file of " + std::to_string(size >> 20) +
                             " MiB exceeds the memory limit of " + std::to_string(maxBytes >> 20) +
                             " MiB (raise it with --max-memory)",
                         path);
    }
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return makeError(ErrorCode::Io, "cannot open for reading", path);
    std::vector<std::byte> data(static_cast<std::size_t>(size));
    in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(size));
    if (static_cast<std::uint64_t>(in.gcount()) != size) {
        return makeError(ErrorCode::Io, "read fewer bytes than the file size", path);
    }
    return data;
}

bool isGzip(std::span<const std::byte> data) {
    return data.size() >= 2 && data[0] == std::byte{0x1f} && data[1] == std::byte{0x8b};
}

std::vector<std::byte> deflate(std::span<const std::byte> data, CompressFormat format) {
    z_stream zs{};
    const int windowBits = format == CompressFormat::Gzip ? 15 + 16 : 15;
    LUCENT_CHECK(deflateInit2(&zs, 6, Z_DEFLATED, windowBits, 8, Z_DEFAULT_STRATEGY) == Z_OK);
    std::vector<std::byte> out(deflateBound(&zs, static_cast<uLong>(data.size())) + 64);
    // zlib counts in uInt (32 bits): feed and drain in chunks so buffers over 4 GiB work.
    constexpr std::size_t kChunk = std::size_t{1} << 30;
    std::size_t consumed = 0;
    std::size_t produced = 0;
    int rc = Z_OK;
    while (rc != Z_STREAM_END) {
        if (produced == out.size())
            out.resize(out.size() + kChunk);
        const auto inChunk = static_cast<uInt>(std::min(data.size() - consumed, kChunk));
        const auto outChunk = static_cast<uInt>(std::min(out.size() - produced, kChunk));
        zs.next_in = reinterpret_cast<Bytef*>(const_cast<std::byte*>(data.data() + consumed));
        zs.avail_in = inChunk;
        zs.next_out = reinterpret_cast<Bytef*>(out.data() + produced);
        zs.avail_out = outChunk;
        const bool last = consumed + inChunk == data.size();
        rc = ::deflate(&zs, last ? Z_FINISH : Z_NO_FLUSH);
        LUCENT_CHECK(rc == Z_OK || rc == Z_STREAM_END || rc == Z_BUF_ERROR);
        consumed += inChunk - zs.avail_in;
        produced += outChunk - zs.avail_out;
    }
    out.resize(produced);
    deflateEnd(&zs);
    return out;
}

Result<void> writeFileAtomically(const fs::path& path, std::span<const std::byte> data) {
    LUCENT_ASSIGN_OR_RETURN(auto file, AtomicFile::create(path));
    file.write(data);
    return file.commit();
}

namespace {

// Large enough that a read costs far more than handing it out, small enough that a 256 MiB
// volume splits evenly over the threads and progress moves smoothly.
constexpr std::size_t kParallelChunk = std::size_t{16} << 20;
// A mapped file's copy releases its pages a chunk at a time: smaller chunks, a lower peak.
constexpr std::size_t kCopyChunk = std::size_t{4} << 20;

int threadsFor(std::size_t bytes, int nThreads, std::size_t chunk = kParallelChunk) {
    if (nThreads <= 0)
        nThreads = defaultThreadCount();
    const std::size_t chunks = (bytes + chunk - 1) / chunk;
    return static_cast<int>(std::clamp<std::size_t>(chunks, 1, static_cast<std::size_t>(nThreads)));
}

// Runs work(first, size) for every `chunk` bytes of `bytes` on `threads` threads, the calling
// one included; after each chunk of its own the calling thread asks `report` (may be empty)
// with the bytes done so far whether to go on. work returns false to stop.
template <class Work>
void forEachChunk(std::size_t bytes,
                  int threads,
                  const Work& work,
                  const std::function<bool(std::size_t)>& report,
                  std::size_t chunk = kParallelChunk) {
    const std::size_t chunks = (bytes + chunk - 1) / chunk;
    std::atomic<std::size_t> next{0};
    std::atomic<std::size_t> done{0};
    std::atomic<bool> stop{false};
    auto loop = [&](bool caller) {
        for (std::size_t c; !stop.load(std::memory_order_relaxed) && (c = next++) < chunks;) {
            const std::size_t first = c * chunk;
            const std::size_t size = std::min(chunk, bytes - first);
            if (!work(first, size)) {
                stop = true;
                return;
            }
            done += size;
            if (caller && report && !report(done.load()))
                stop = true;
        }
    };
    std::vector<std::thread> helpers;
    for (int t = 1; t < threads; ++t) helpers.emplace_back(loop, false);
    loop(true);
    for (auto& h : helpers) h.join();
}

struct Mapping {
    const std::byte* begin;
    std::size_t size;
};
// The live FileBytes mappings, so that copyBytes releases pages of mappings only.
std::mutex gMappingsMutex;
std::vector<Mapping> gMappings;

void releaseMappedPages(std::span<const std::byte> part) {
    constexpr std::uintptr_t kPage = 4096;
    const std::lock_guard lock(gMappingsMutex);
    for (const Mapping& m : gMappings) {
        if (part.data() < m.begin || part.data() + part.size() > m.begin + m.size)
            continue;
        // Whole pages inside the part only: a neighbouring chunk may still be copied.
        const auto begin =
            (reinterpret_cast<std::uintptr_t>(part.data()) + kPage - 1) & ~(kPage - 1);
        const auto end =
            (reinterpret_cast<std::uintptr_t>(part.data()) + part.size()) & ~(kPage - 1);
        if (end > begin)
            ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_DONTNEED);
        return;
    }
}

}  // namespace

Result<void> readFileInto(const fs::path& path,
                          std::uint64_t offset,
                          std::span<std::byte> out,
                          const ProgressFn& progress,
                          int nThreads) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return makeError(ErrorCode::Io,
                         std::string("cannot open for reading: ") + std::strerror(errno), path);
    std::mutex errorMutex;
    std::optional<Error> failure;
    auto fail = [&](Error e) {
        const std::lock_guard lock(errorMutex);
        if (!failure)
            failure = std::move(e);
        return false;
    };
    auto work = [&](std::size_t first, std::size_t size) {
        std::size_t got = 0;
        while (got < size) {
            const ssize_t r = ::pread(fd, out.data() + first + got, size - got,
                                      static_cast<off_t>(offset + first + got));
            if (r < 0 && errno == EINTR)
                continue;
            if (r < 0)
                return fail(makeError(ErrorCode::Io,
                                      std::string("read failed: ") + std::strerror(errno), path));
            if (r == 0) {
                return fail(makeError(ErrorCode::Truncated,
                                      "data ends at byte " + std::to_string(offset + first + got) +
                                          ", but " + std::to_string(offset + out.size()) +
                                          " bytes are needed",
                                      path));
            }
            got += static_cast<std::size_t>(r);
        }
        return true;
    };
    bool cancelled = false;
    std::function<bool(std::size_t)> report;
    if (progress) {
        report = [&](std::size_t done) {
            if (done >= out.size())
                return true;  // 1.0 is reported once, after the join
            cancelled = !progress(double(done) / double(out.size()));
            return !cancelled;
        };
    }
    forEachChunk(out.size(), threadsFor(out.size(), nThreads), work, report);
    ::close(fd);
    if (failure)
        return *failure;
    // The last chunk may have been a helper's.
    if (progress && !cancelled)
        cancelled = !progress(1.0);
    if (cancelled)
        return makeError(ErrorCode::Cancelled, "reading cancelled", path);
    return {};
}

Result<FileBytes> FileBytes::open(const fs::path& path, std::uint64_t maxBytes) {
    // Below this a read costs less than setting up and tearing down a mapping.
    constexpr std::uint64_t kMapFrom = std::uint64_t{1} << 20;
    std::error_code ec;
    const bool regular = fs::is_regular_file(path, ec);
    const auto size = regular ? fs::file_size(path, ec) : 0;
    FileBytes f;
    if (regular && !ec && size >= kMapFrom && size <= maxBytes) {
        const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd >= 0) {
            void* map =
                ::mmap(nullptr, static_cast<std::size_t>(size), PROT_READ, MAP_PRIVATE, fd, 0);
            ::close(fd);
            if (map != MAP_FAILED) {
                ::madvise(map, static_cast<std::size_t>(size), MADV_SEQUENTIAL);
                f.map_ = map;
                f.mapBytes_ = static_cast<std::size_t>(size);
                f.bytes_ = {static_cast<const std::byte*>(map), f.mapBytes_};
                const std::lock_guard lock(gMappingsMutex);
                gMappings.push_back({f.bytes_.data(), f.mapBytes_});
                return f;
            }
        }
    }
    // Small files, and whatever cannot be mapped, with readFile's checks and messages.
    LUCENT_ASSIGN_OR_RETURN(f.buffer_, readFile(path, maxBytes));
    f.bytes_ = f.buffer_;
    return f;
}

FileBytes::FileBytes(FileBytes&& other) noexcept
    : buffer_(std::move(other.buffer_)), map_(other.map_), mapBytes_(other.mapBytes_) {
    bytes_ = map_ ? other.bytes_ : std::span<const std::byte>(buffer_);
    other.map_ = nullptr;
    other.mapBytes_ = 0;
    other.bytes_ = {};
}

FileBytes::~FileBytes() {
    if (!map_)
        return;
    {
        const std::lock_guard lock(gMappingsMutex);
        std::erase_if(gMappings, [&](const Mapping& m) { return m.begin == bytes_.data(); });
    }
    ::munmap(map_, mapBytes_);
}

void copyBytes(std::span<std::byte> dst, std::span<const std::byte> src, int nThreads) {
    LUCENT_CHECK(dst.size() == src.size());
    forEachChunk(
        src.size(), threadsFor(src.size(), nThreads, kCopyChunk),
        [&](std::size_t first, std::size_t size) {
            std::memcpy(dst.data() + first, src.data() + first, size);
            releaseMappedPages(src.subspan(first, size));
            return true;
        },
        {}, kCopyChunk);
}

namespace {
template <class Word, class Swap>
void swapWords(std::span<std::byte> part, Swap swap) {
    for (std::size_t i = 0; i + sizeof(Word) <= part.size(); i += sizeof(Word)) {
        Word w;
        std::memcpy(&w, part.data() + i, sizeof(Word));
        w = swap(w);
        std::memcpy(part.data() + i, &w, sizeof(Word));
    }
}
}  // namespace

void swapBytesInPlace(std::span<std::byte> data, std::size_t elementSize) {
    if (elementSize <= 1)
        return;
    auto swapPart = [elementSize](std::span<std::byte> part) {
        switch (elementSize) {
            case 2:
                return swapWords<std::uint16_t>(
                    part, [](std::uint16_t w) { return __builtin_bswap16(w); });
            case 4:
                return swapWords<std::uint32_t>(
                    part, [](std::uint32_t w) { return __builtin_bswap32(w); });
            case 8:
                return swapWords<std::uint64_t>(
                    part, [](std::uint64_t w) { return __builtin_bswap64(w); });
            default:
                break;
        }
        for (std::size_t i = 0; i + elementSize <= part.size(); i += elementSize) {
            std::reverse(part.begin() + static_cast<std::ptrdiff_t>(i),
                         part.begin() + static_cast<std::ptrdiff_t>(i + elementSize));
        }
    };
    // Chunks of whole elements (kParallelChunk is a multiple of 2, 4 and 8; others go serially).
    if (kParallelChunk % elementSize != 0)
        return swapPart(data);
    forEachChunk(data.size(), threadsFor(data.size(), 0),
                 [&](std::size_t first, std::size_t size) {
                     swapPart(data.subspan(first, size));
                     return true;
                 },
                 {});
}

}  // namespace lucent::io
