#include <libdeflate.h>
#include <lucent/io/file_util.h>
#include <lucent/io/inflate.h>
#include <sys/mman.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstring>
#include <fstream>
#include <thread>

namespace lucent::io {

namespace fs = std::filesystem;

namespace {
// zlib counts in uInt (32 bits): feed and drain at most this much per call.
constexpr std::size_t kMaxZlibChunk = std::size_t{1} << 30;
constexpr std::size_t kFileChunk = std::size_t{1} << 17;
}  // namespace

struct Inflater::State {
    z_stream zs{};
    bool initialised = false;
    DeflateWrapper wrapper = DeflateWrapper::GzipOrZlib;
    fs::path path;
    // Input in memory: the part not yet handed to zlib starts at memoryPos.
    std::span<const std::byte> memory;
    std::size_t memoryPos = 0;
    // Input from a file: read in chunks into buffer.
    std::unique_ptr<std::ifstream> file;  // only for file input (a stream costs allocations)
    bool fromFile = false;
    std::vector<std::byte> buffer;
    bool ended = false;
    bool truncated = false;
    bool betweenMembers = false;
    std::uint64_t produced = 0;

    ~State() {
        if (initialised)
            inflateEnd(&zs);
    }

    // Hands zlib more input when it has none; false when there is no more.
    bool refill() {
        if (zs.avail_in > 0)
            return true;
        if (!fromFile) {
            const std::size_t take = std::min(memory.size() - memoryPos, kMaxZlibChunk);
            zs.next_in =
                reinterpret_cast<Bytef*>(const_cast<std::byte*>(memory.data() + memoryPos));
            zs.avail_in = static_cast<uInt>(take);
            memoryPos += take;
            return take > 0;
        }
        file->read(reinterpret_cast<char*>(buffer.data()),
                   static_cast<std::streamsize>(kFileChunk));
        const auto got = static_cast<std::size_t>(file->gcount());
        zs.next_in = reinterpret_cast<Bytef*>(buffer.data());
        zs.avail_in = static_cast<uInt>(got);
        return got > 0;
    }

    // Whether another gzip member starts at the next input byte (after a member ended).
    bool gzipMemberFollows() {
        if (wrapper != DeflateWrapper::GzipOrZlib)
            return false;
        if (!fromFile) {
            const std::size_t next = memoryPos - zs.avail_in;
            return isGzip(memory.subspan(next));
        }
        if (zs.avail_in < 2) {
            // Move the byte left over to the front and read on behind it: the magic is 2 bytes.
            const std::size_t kept = zs.avail_in;
            if (kept > 0)
                std::memmove(buffer.data(), zs.next_in, kept);
            file->read(reinterpret_cast<char*>(buffer.data() + kept),
                       static_cast<std::streamsize>(kFileChunk - kept));
            zs.next_in = reinterpret_cast<Bytef*>(buffer.data());
            zs.avail_in = static_cast<uInt>(kept + static_cast<std::size_t>(file->gcount()));
        }
        return isGzip({reinterpret_cast<const std::byte*>(zs.next_in), zs.avail_in});
    }

    Error corrupt() const {
        return makeError(
            ErrorCode::InvalidFormat,
            std::string("corrupt compressed data (") + (zs.msg ? zs.msg : "zlib error") + ")",
            path);
    }
};

Inflater::Inflater(std::unique_ptr<State> state) : state_(std::move(state)) {}
Inflater::Inflater(Inflater&&) noexcept = default;
Inflater& Inflater::operator=(Inflater&&) noexcept = default;
Inflater::~Inflater() = default;

namespace {
Result<void> initialise(z_stream& zs, DeflateWrapper wrapper, const fs::path& path) {
    // 15 + 32: the largest window, gzip or zlib header detected; -15: raw deflate.
    const int windowBits = wrapper == DeflateWrapper::Raw ? -15 : 15 + 32;
    if (inflateInit2(&zs, windowBits) != Z_OK)
        return makeError(ErrorCode::Internal, "zlib inflateInit2 failed", path);
    return {};
}
}  // namespace

Result<Inflater> Inflater::fromMemory(std::span<const std::byte> compressed,
                                      DeflateWrapper wrapper,
                                      const fs::path& path) {
    auto state = std::make_unique<State>();
    state->wrapper = wrapper;
    state->path = path;
    state->memory = compressed;
    LUCENT_TRY(initialise(state->zs, wrapper, path));
    state->initialised = true;
    return Inflater(std::move(state));
}

Result<Inflater> Inflater::fromFile(const fs::path& path,
                                    std::uint64_t offset,
                                    DeflateWrapper wrapper) {
    auto state = std::make_unique<State>();
    state->wrapper = wrapper;
    state->path = path;
    state->fromFile = true;
    state->file = std::make_unique<std::ifstream>(path, std::ios::binary);
    if (!*state->file)
        return makeError(ErrorCode::Io, "cannot open for reading", path);
    state->file->seekg(static_cast<std::streamoff>(offset));
    if (!*state->file)
        return makeError(ErrorCode::Io, "cannot seek to byte " + std::to_string(offset), path);
    state->buffer.resize(kFileChunk);
    LUCENT_TRY(initialise(state->zs, wrapper, path));
    state->initialised = true;
    return Inflater(std::move(state));
}

Result<std::size_t> Inflater::read(std::span<std::byte> out) {
    State& s = *state_;
    std::size_t done = 0;
    while (done < out.size() && !s.ended) {
        // Without new input zlib may still owe output (a match it has decoded).
        const bool haveInput = s.refill();
        s.betweenMembers = false;
        const auto room = static_cast<uInt>(std::min(out.size() - done, kMaxZlibChunk));
        s.zs.next_out = reinterpret_cast<Bytef*>(out.data() + done);
        s.zs.avail_out = room;
        const int rc = ::inflate(&s.zs, Z_NO_FLUSH);
        const std::size_t wrote = room - s.zs.avail_out;
        done += wrote;
        s.produced += wrote;
        if (rc == Z_STREAM_END) {
            if (s.gzipMemberFollows()) {
                inflateReset(&s.zs);  // concatenated gzip members continue the stream
                s.betweenMembers = true;
                continue;
            }
            s.ended = true;
            break;
        }
        if (rc != Z_OK && rc != Z_BUF_ERROR)
            return s.corrupt();
        if (!haveInput && wrote == 0) {
            s.truncated = true;  // no input left and no progress: the stream is cut short
            break;
        }
    }
    return done;
}

bool Inflater::ended() const {
    return state_->ended;
}
bool Inflater::truncated() const {
    return state_->truncated;
}
bool Inflater::betweenMembers() const {
    return state_->betweenMembers;
}
std::uint64_t Inflater::produced() const {
    return state_->produced;
}
const fs::path& Inflater::path() const {
    return state_->path;
}

namespace {

// Reads the whole stream into `out` (std::string or std::vector<std::byte>), growing it by
// doubling up to maxBytes.
template <class Buffer>
Result<void> readAll(Inflater& in,
                     std::uint64_t maxBytes,
                     std::size_t initialBytes,
                     const std::string& what,
                     Buffer& out) {
    out.resize(static_cast<std::size_t>(std::min<std::uint64_t>(maxBytes, initialBytes)));
    std::size_t produced = 0;
    while (true) {
        if (produced == out.size()) {
            if (out.size() >= maxBytes) {
                // Full: fine only if the stream ends right here.
                std::byte probe[1];
                LUCENT_ASSIGN_OR_RETURN(const std::size_t extra, in.read(probe));
                if (extra == 0 && in.ended())
                    break;
                if (extra == 0 && in.truncated())
                    return makeError(ErrorCode::Truncated, what + " ends early", in.path());
                return makeError(ErrorCode::TooLarge,
                                 what + " expands beyond the memory limit of " +
                                     std::to_string(maxBytes >> 20) +
                                     " MiB (raise it with --max-memory)",
                                 in.path());
            }
            out.resize(static_cast<std::size_t>(
                std::min<std::uint64_t>(maxBytes, std::max<std::size_t>(out.size(), 1) * 2)));
        }
        auto* base = reinterpret_cast<std::byte*>(out.data());
        LUCENT_ASSIGN_OR_RETURN(
            const std::size_t got,
            in.read(std::span<std::byte>(base + produced, out.size() - produced)));
        produced += got;
        if (in.ended())
            break;
        if (in.truncated())
            return makeError(ErrorCode::Truncated, what + " ends early", in.path());
    }
    out.resize(produced);
    return {};
}

}  // namespace

Result<std::vector<std::byte>> inflateAll(std::span<const std::byte> compressed,
                                          std::uint64_t maxBytes,
                                          const fs::path& path,
                                          DeflateWrapper wrapper) {
    LUCENT_ASSIGN_OR_RETURN(auto in, Inflater::fromMemory(compressed, wrapper, path));
    std::vector<std::byte> out;
    LUCENT_TRY(readAll(in, maxBytes, std::max<std::size_t>(compressed.size() * 4, 1 << 16),
                       "compressed data", out));
    return out;
}

Result<std::string> inflateAllToString(Inflater& inflater,
                                       std::uint64_t maxBytes,
                                       const std::string& what) {
    std::string out;
    LUCENT_TRY(readAll(inflater, maxBytes, std::size_t{1} << 16, what, out));
    return out;
}

Result<std::vector<std::byte>> inflatePrefix(std::span<const std::byte> compressed,
                                             std::uint64_t maxBytes,
                                             const fs::path& path,
                                             const ProgressFn& progress) {
    LUCENT_ASSIGN_OR_RETURN(auto in,
                            Inflater::fromMemory(compressed, DeflateWrapper::GzipOrZlib, path));
    // Grows as output arrives, so a small stream whose header claims a huge size allocates
    // little; with progress, 4 MiB steps (a 1 GiB .nii.gz inflates for seconds).
    std::vector<std::byte> out(
        static_cast<std::size_t>(std::min<std::uint64_t>(maxBytes, 1 << 16)));
    const std::size_t step = progress ? std::size_t{1} << 22 : kMaxZlibChunk;
    std::size_t produced = 0;
    while (produced < maxBytes && !in.ended() && !in.truncated()) {
        if (produced == out.size())
            out.resize(static_cast<std::size_t>(std::min<std::uint64_t>(maxBytes, out.size() * 2)));
        const std::size_t room = std::min(out.size() - produced, step);
        LUCENT_ASSIGN_OR_RETURN(const std::size_t got,
                                in.read(std::span<std::byte>(out).subspan(produced, room)));
        produced += got;
        if (progress && !progress(double(produced) / double(maxBytes)))
            return makeError(ErrorCode::Cancelled, "reading cancelled", path);
    }
    out.resize(produced);
    return out;
}

namespace {

// The streaming path of inflateInto: zlib, 4 MiB at a time when progress is reported.
Result<bool> inflateIntoStreaming(std::span<const std::byte> compressed,
                                  std::span<std::byte> out,
                                  const fs::path& path,
                                  const ProgressFn& progress) {
    LUCENT_ASSIGN_OR_RETURN(auto in,
                            Inflater::fromMemory(compressed, DeflateWrapper::GzipOrZlib, path));
    const std::size_t step = progress ? std::size_t{1} << 22 : out.size();
    std::size_t got = 0;
    while (got < out.size()) {
        LUCENT_ASSIGN_OR_RETURN(const std::size_t part,
                                in.read(out.subspan(got, std::min(step, out.size() - got))));
        got += part;
        if (progress && !progress(double(got) / double(out.size())))
            return makeError(ErrorCode::Cancelled, "reading cancelled", path);
        if (in.ended() || in.truncated())
            break;
    }
    if (got < out.size()) {
        const std::string expected = std::to_string(out.size());
        if (in.ended()) {
            return makeError(
                ErrorCode::Truncated,
                "compressed data holds " + std::to_string(got) + " bytes, expected " + expected,
                path);
        }
        return makeError(
            ErrorCode::Truncated,
            "compressed data ends after " + std::to_string(got) + " of " + expected + " bytes",
            path);
    }
    if (in.ended() || in.betweenMembers())
        return in.betweenMembers();
    // All wanted bytes are out; see whether the stream ends here (checksum included).
    std::array<std::byte, 64> scratch{};
    LUCENT_ASSIGN_OR_RETURN(const std::size_t more, in.read(scratch));
    return more > 0;
}

bool isZlibHeader(std::span<const std::byte> data) {
    if (data.size() < 2)
        return false;
    const auto cmf = static_cast<unsigned>(data[0]), flg = static_cast<unsigned>(data[1]);
    return (cmf & 0x0f) == 8 && (cmf >> 4) <= 7 && (cmf * 256 + flg) % 31 == 0;
}

// The last 4 bytes of a gzip file: ISIZE, the last member's size mod 2^32.
std::uint32_t gzipTrailerSize(std::span<const std::byte> data) {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i)
        v |= std::uint32_t(data[data.size() - 4 + std::size_t(i)]) << (8 * i);
    return v;
}

enum class Whole { Done, Continues, Fallback };

// libdeflate over the whole stream into out. Fallback when it cannot tell (the stream goes
// on past out, is corrupt or cut short): the streaming path then decides, with its messages.
Whole inflateWhole(std::span<const std::byte> compressed, std::span<std::byte> out, bool gzip) {
    const std::unique_ptr<libdeflate_decompressor, void (*)(libdeflate_decompressor*)> d(
        libdeflate_alloc_decompressor(), libdeflate_free_decompressor);
    if (!d)
        return Whole::Fallback;
    std::size_t inBytes = 0, outBytes = 0;
    const libdeflate_result r =
        gzip ? libdeflate_gzip_decompress_ex(d.get(), compressed.data(), compressed.size(),
                                             out.data(), out.size(), &inBytes, &outBytes)
             : libdeflate_zlib_decompress_ex(d.get(), compressed.data(), compressed.size(),
                                             out.data(), out.size(), &inBytes, &outBytes);
    if (r != LIBDEFLATE_SUCCESS || outBytes != out.size())
        return Whole::Fallback;
    // As the Inflater: a gzip member that follows continues the stream; anything else after
    // the end is ignored.
    return gzip && isGzip(compressed.subspan(inBytes)) ? Whole::Continues : Whole::Done;
}

// How much of a new buffer has been written, front to back: its leading resident pages (a
// fresh anonymous page becomes resident when first written). For progress only.
std::size_t writtenPrefix(std::span<const std::byte> buffer) {
    constexpr std::uintptr_t kPage = 4096;
    const auto begin = (reinterpret_cast<std::uintptr_t>(buffer.data()) + kPage - 1) & ~(kPage - 1);
    const auto end =
        (reinterpret_cast<std::uintptr_t>(buffer.data()) + buffer.size()) & ~(kPage - 1);
    if (end <= begin)
        return 0;
    auto resident = [&](std::size_t page) {
        unsigned char v = 0;
        return ::mincore(reinterpret_cast<void*>(begin + page * kPage), kPage, &v) == 0 &&
               (v & 1) != 0;
    };
    std::size_t lo = 0, hi = (end - begin) / kPage;  // pages [0, lo) are resident
    while (lo < hi) {
        const std::size_t mid = lo + (hi - lo) / 2;
        if (resident(mid))
            lo = mid + 1;
        else
            hi = mid;
    }
    return std::min(buffer.size(),
                    begin - reinterpret_cast<std::uintptr_t>(buffer.data()) + lo * kPage);
}

}  // namespace

Result<bool> inflateInto(std::span<const std::byte> compressed,
                         std::span<std::byte> out,
                         const fs::path& path,
                         const ProgressFn& progress) {
    const bool gzip = isGzip(compressed);
    const bool whole = (gzip && compressed.size() >= 18 &&
                        gzipTrailerSize(compressed) == static_cast<std::uint32_t>(out.size())) ||
                       (!gzip && isZlibHeader(compressed));
    // Below this, streaming with progress costs little and moves the bar smoothly.
    constexpr std::size_t kWholeWithProgressFrom = std::size_t{64} << 20;
    if (!whole || out.empty() || (progress && out.size() < kWholeWithProgressFrom))
        return inflateIntoStreaming(compressed, out, path, progress);
    Whole result = Whole::Fallback;
    if (!progress) {
        result = inflateWhole(compressed, out, gzip);
    } else {
        // libdeflate cannot report progress: it runs on a helper thread while this one
        // reports how much of out it has written (and waits for it when cancelled).
        std::atomic<bool> finished{false};
        std::thread worker([&] {
            result = inflateWhole(compressed, out, gzip);
            finished = true;
        });
        bool cancelled = false;
        double shown = 0;  // never backwards (pages written before this read count too)
        while (!finished) {
            std::this_thread::sleep_for(std::chrono::milliseconds(25));
            shown = std::max(shown, double(writtenPrefix(out)) / double(out.size()));
            if (!cancelled && !finished && !progress(std::min(shown, 0.99)))
                cancelled = true;
        }
        worker.join();
        if (cancelled)
            return makeError(ErrorCode::Cancelled, "reading cancelled", path);
        if (result != Whole::Fallback && !progress(1.0))
            return makeError(ErrorCode::Cancelled, "reading cancelled", path);
    }
    if (result == Whole::Fallback)
        return inflateIntoStreaming(compressed, out, path, progress);
    return result == Whole::Continues;
}

std::vector<std::byte> inflateForSniffing(std::span<const std::byte> head, std::size_t maxBytes) {
    auto in = Inflater::fromMemory(head, DeflateWrapper::GzipOrZlib, {});
    if (!in)
        return {};
    std::vector<std::byte> out(maxBytes);
    auto got = in->read(out);
    // On corrupt data keep what decoded before it.
    out.resize(got ? *got : static_cast<std::size_t>(in->produced()));
    return out;
}

}  // namespace lucent::io
