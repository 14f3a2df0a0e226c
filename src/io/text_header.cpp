#include "text_header.h"

#include <lucent/io/file_util.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <system_error>
#include <type_traits>

#include "reader_limits.h"

namespace lucent::io::detail {

namespace fs = std::filesystem;

// --- text ---------------------------------------------------------------------------------

namespace {
bool isSpace(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}
}  // namespace

std::string_view trim(std::string_view s) {
    while (!s.empty() && isSpace(s.front())) s.remove_prefix(1);
    while (!s.empty() && isSpace(s.back())) s.remove_suffix(1);
    return s;
}

std::vector<std::string_view> splitWords(std::string_view s) {
    std::vector<std::string_view> words;
    std::size_t i = 0;
    while (i < s.size()) {
        while (i < s.size() && isSpace(s[i])) ++i;
        const std::size_t start = i;
        while (i < s.size() && !isSpace(s[i])) ++i;
        if (i > start)
            words.push_back(s.substr(start, i - start));
    }
    return words;
}

std::string toLower(std::string_view s) {
    std::string out(s);
    for (char& c : out) {
        if (c >= 'A' && c <= 'Z')
            c = static_cast<char>(c - 'A' + 'a');
    }
    return out;
}

bool equalsIgnoreCase(std::string_view a, std::string_view b) {
    return a.size() == b.size() && toLower(a) == toLower(b);
}

std::optional<double> parseDouble(std::string_view token) {
    token = trim(token);
    if (!token.empty() && token.front() == '+')
        token.remove_prefix(1);
    if (token.empty())
        return std::nullopt;
    double v = 0;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (ec == std::errc::result_out_of_range) {
        // Overflow or underflow: infinite (rejected later by the callers) or zero.
        const bool negative = token.front() == '-';
        const std::size_t e = token.find_first_of("eE");
        const bool tiny =
            e != std::string_view::npos && e + 1 < token.size() && token[e + 1] == '-';
        const double magnitude = tiny ? 0.0 : std::numeric_limits<double>::infinity();
        return negative ? -magnitude : magnitude;
    }
    if (ec != std::errc() || ptr != token.data() + token.size())
        return std::nullopt;
    return v;
}

std::optional<std::int64_t> parseInt(std::string_view token) {
    token = trim(token);
    if (!token.empty() && token.front() == '+')
        token.remove_prefix(1);
    if (token.empty())
        return std::nullopt;
    std::int64_t v = 0;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (ec != std::errc() || ptr != token.data() + token.size())
        return std::nullopt;
    return v;
}

std::optional<std::vector<double>> parseDoubles(std::string_view s) {
    std::vector<double> values;
    for (std::string_view w : splitWords(s)) {
        auto v = parseDouble(w);
        if (!v)
            return std::nullopt;
        values.push_back(*v);
    }
    return values;
}

std::optional<std::vector<std::int64_t>> parseInts(std::string_view s) {
    std::vector<std::int64_t> values;
    for (std::string_view w : splitWords(s)) {
        auto v = parseInt(w);
        if (!v)
            return std::nullopt;
        values.push_back(*v);
    }
    return values;
}

std::string formatDouble(double v) {
    if (v == 0)
        return "0";  // also turns -0 into 0
    std::array<char, 40> buf{};
    std::snprintf(buf.data(), buf.size(), "%.17g", v);
    return buf.data();
}

std::string showValue(std::string_view s) {
    constexpr std::size_t kMax = 60;
    std::string out = "\"";
    for (char c : s.substr(0, kMax)) out += (c >= 32 && c < 127) ? c : '?';
    if (s.size() > kMax)
        out += "...";
    out += "\"";
    return out;
}

Error withPath(Error e, const fs::path& path) {
    if (e.path.empty())
        e.path = path;
    return e;
}

// --- samples ------------------------------------------------------------------------------

std::size_t elementSize(ElementType type) {
    switch (type) {
        case ElementType::Int8:
        case ElementType::UInt8:
            return 1;
        case ElementType::Int16:
        case ElementType::UInt16:
            return 2;
        case ElementType::Int32:
        case ElementType::UInt32:
        case ElementType::Float32:
            return 4;
        case ElementType::Int64:
        case ElementType::UInt64:
        case ElementType::Float64:
            return 8;
    }
    return 1;
}

const char* toString(ElementType type) {
    switch (type) {
        case ElementType::Int8:
            return "int8";
        case ElementType::UInt8:
            return "uint8";
        case ElementType::Int16:
            return "int16";
        case ElementType::UInt16:
            return "uint16";
        case ElementType::Int32:
            return "int32";
        case ElementType::UInt32:
            return "uint32";
        case ElementType::Int64:
            return "int64";
        case ElementType::UInt64:
            return "uint64";
        case ElementType::Float32:
            return "float32";
        case ElementType::Float64:
            return "float64";
    }
    return "unknown";
}

namespace {

// The largest Lucent type a sample type can turn into (for the size check before reading).
VoxelType worstCaseVoxelType(ElementType type) {
    switch (type) {
        case ElementType::UInt8:
            return VoxelType::UInt8;
        case ElementType::Int8:
        case ElementType::Int16:
            return VoxelType::Int16;
        case ElementType::UInt16:
            return VoxelType::UInt16;
        default:
            return VoxelType::Float32;
    }
}

std::optional<VoxelType> nativeVoxelType(ElementType type) {
    switch (type) {
        case ElementType::UInt8:
            return VoxelType::UInt8;
        case ElementType::Int16:
            return VoxelType::Int16;
        case ElementType::UInt16:
            return VoxelType::UInt16;
        case ElementType::Float32:
            return VoxelType::Float32;
        default:
            return std::nullopt;
    }
}

template <class Src>
Src loadSample(const std::byte* p, bool swap) {
    std::array<std::byte, sizeof(Src)> raw;
    std::memcpy(raw.data(), p, sizeof(Src));
    if (swap)
        std::reverse(raw.begin(), raw.end());
    Src v;
    std::memcpy(&v, raw.data(), sizeof(Src));
    return v;
}

// Double to float without the undefined behaviour of an out-of-range conversion.
float toFloat(double v) {
    constexpr double kMax = std::numeric_limits<float>::max();
    if (v > kMax)
        return std::numeric_limits<float>::infinity();
    if (v < -kMax)
        return -std::numeric_limits<float>::infinity();
    return static_cast<float>(v);
}

template <class Src, class Dst>
void convertSamples(std::span<const std::byte> samples,
                    std::size_t components,
                    bool swap,
                    std::span<Dst> out) {
    const std::size_t stride = components * sizeof(Src);
    for (std::size_t i = 0; i < out.size(); ++i) {
        const Src v = loadSample<Src>(samples.data() + i * stride, swap);
        if constexpr (std::is_same_v<Dst, float>) {
            out[i] = toFloat(static_cast<double>(v));
        } else {
            out[i] = static_cast<Dst>(v);
        }
    }
}

struct SampleRange {
    double min = 0;
    double max = 0;
};

template <class Src>
SampleRange scanRange(std::span<const std::byte> samples,
                      std::size_t count,
                      std::size_t components,
                      bool swap) {
    SampleRange r{std::numeric_limits<double>::infinity(),
                  -std::numeric_limits<double>::infinity()};
    const std::size_t stride = components * sizeof(Src);
    for (std::size_t i = 0; i < count; ++i) {
        const auto v = static_cast<double>(loadSample<Src>(samples.data() + i * stride, swap));
        r.min = std::min(r.min, v);
        r.max = std::max(r.max, v);
    }
    return r;
}

template <class Src>
Result<Volume> convertTyped(const VolumeGeometry& geometry,
                            ElementType type,
                            bool swap,
                            std::span<const std::byte> samples,
                            std::size_t components,
                            std::uint64_t maxBytes) {
    const auto count = static_cast<std::size_t>(geometry.voxelCount());
    VoxelType target = VoxelType::Float32;
    std::string note;
    if constexpr (std::is_integral_v<Src>) {
        if (sizeof(Src) == 1) {
            target = std::is_signed_v<Src> ? VoxelType::Int16 : VoxelType::UInt8;
        } else {
            const SampleRange r = scanRange<Src>(samples, count, components, swap);
            if (r.min >= -32768 && r.max <= 32767) {
                target = VoxelType::Int16;
            } else if (r.min >= 0 && r.max <= 65535) {
                target = VoxelType::UInt16;
            } else {
                target = VoxelType::Float32;
                if (std::max(std::abs(r.min), std::abs(r.max)) > 16777216.0) {
                    note = std::string(toString(type)) +
                           " samples stored as float32; values beyond 2^24 are rounded";
                }
            }
        }
        if (note.empty() && sizeof(Src) > 1) {
            note = std::string(toString(type)) + " samples stored exactly as " + toString(target);
        }
    } else {
        if (sizeof(Src) == 8)
            note = "float64 samples stored as float32";
    }
    auto volume = Volume::create(geometry, target, maxBytes);
    if (!volume)
        return std::move(volume).error();
    visitVoxels(*volume, [&](auto span) { convertSamples<Src>(samples, components, swap, span); });
    if (!note.empty())
        volume->info().notes.push_back(note);
    return volume;
}

}  // namespace

Result<std::uint64_t> sampleBytes(const Vec3i& dims,
                                  std::uint64_t components,
                                  ElementType type,
                                  std::uint64_t maxBytes,
                                  const fs::path& path) {
    if (auto ok = checkVolumeSize(dims, worstCaseVoxelType(type), maxBytes); !ok) {
        return withPath(ok.error(), path);
    }
    if (components == 0)
        return makeError(ErrorCode::InvalidFormat, "zero samples per voxel", path);
    std::uint64_t bytes = elementSize(type);
    for (std::uint64_t f : {static_cast<std::uint64_t>(dims.x), static_cast<std::uint64_t>(dims.y),
                            static_cast<std::uint64_t>(dims.z), components}) {
        if (bytes > maxBytes / f) {
            return makeError(ErrorCode::TooLarge,
                             "sample data of " + std::to_string(dims.x) + "x" +
                                 std::to_string(dims.y) + "x" + std::to_string(dims.z) + "x" +
                                 std::to_string(components) + " " + toString(type) +
                                 " values exceeds the " + std::to_string(maxBytes >> 20) +
                                 " MiB memory limit (raise it with --max-memory)",
                             path);
        }
        bytes *= f;
    }
    return bytes;
}

Result<Volume> volumeFromSamples(const VolumeGeometry& geometry,
                                 ElementType type,
                                 bool bigEndian,
                                 std::span<const std::byte> samples,
                                 std::size_t components,
                                 std::uint64_t maxBytes,
                                 const fs::path& path) {
    if (auto ok = geometry.validate(); !ok)
        return withPath(ok.error(), path);
    auto bytes = sampleBytes(geometry.dims, components, type, maxBytes, path);
    if (!bytes)
        return std::move(bytes).error();
    LUCENT_CHECK(samples.size() == *bytes);
    const bool swap = bigEndian != (std::endian::native == std::endian::big);

    Result<Volume> volume = makeError(ErrorCode::Internal, "unconverted", path);
    const auto native = nativeVoxelType(type);
    if (native && components == 1) {
        volume = Volume::create(geometry, *native, maxBytes);
        if (volume) {
            std::memcpy(volume->bytes().data(), samples.data(), samples.size());
            if (swap)
                swapBytesInPlace(volume->bytes(), elementSize(type));
        }
    } else {
        switch (type) {
            case ElementType::Int8:
                volume =
                    convertTyped<std::int8_t>(geometry, type, swap, samples, components, maxBytes);
                break;
            case ElementType::UInt8:
                volume =
                    convertTyped<std::uint8_t>(geometry, type, swap, samples, components, maxBytes);
                break;
            case ElementType::Int16:
                volume =
                    convertTyped<std::int16_t>(geometry, type, swap, samples, components, maxBytes);
                break;
            case ElementType::UInt16:
                volume = convertTyped<std::uint16_t>(geometry, type, swap, samples, components,
                                                     maxBytes);
                break;
            case ElementType::Int32:
                volume =
                    convertTyped<std::int32_t>(geometry, type, swap, samples, components, maxBytes);
                break;
            case ElementType::UInt32:
                volume = convertTyped<std::uint32_t>(geometry, type, swap, samples, components,
                                                     maxBytes);
                break;
            case ElementType::Int64:
                volume =
                    convertTyped<std::int64_t>(geometry, type, swap, samples, components, maxBytes);
                break;
            case ElementType::UInt64:
                volume = convertTyped<std::uint64_t>(geometry, type, swap, samples, components,
                                                     maxBytes);
                break;
            case ElementType::Float32:
                volume = convertTyped<float>(geometry, type, swap, samples, components, maxBytes);
                break;
            case ElementType::Float64:
                volume = convertTyped<double>(geometry, type, swap, samples, components, maxBytes);
                break;
        }
    }
    if (!volume)
        return withPath(std::move(volume).error(), path);
    if (components > 1) {
        volume->info().notes.push_back("kept the first of " + std::to_string(components) +
                                       " components per voxel");
    }
    return volume;
}

Result<Volume> buildVolume(const VolumeGeometry& geometry,
                           ElementType type,
                           std::size_t components,
                           bool bigEndian,
                           std::uint64_t maxBytes,
                           std::uint64_t heldBytes,
                           const fs::path& path,
                           const std::function<Result<void>(std::span<std::byte>)>& fill) {
    if (auto ok = geometry.validate(); !ok)
        return withPath(ok.error(), path);
    auto bytes = sampleBytes(geometry.dims, components, type, maxBytes, path);
    if (!bytes)
        return std::move(bytes).error();
    const auto native = nativeVoxelType(type);
    // The peak: what the caller holds, the voxels, and the samples when they are converted.
    const std::uint64_t voxelBytes = static_cast<std::uint64_t>(geometry.voxelCount()) *
                                     bytesPerVoxel(native ? *native : worstCaseVoxelType(type));
    const std::uint64_t temporary = native && components == 1 ? 0 : *bytes;
    const std::uint64_t peak = heldBytes + voxelBytes + temporary;
    if (peak < heldBytes || peak > maxBytes) {
        return makeError(ErrorCode::TooLarge,
                         "reading it needs " + std::to_string(peak >> 20) + " MiB at its peak (" +
                             std::to_string(heldBytes >> 20) + " MiB of file data, " +
                             std::to_string(temporary >> 20) + " MiB of samples to convert, " +
                             std::to_string(voxelBytes >> 20) + " MiB of voxels), more than the " +
                             std::to_string(maxBytes >> 20) +
                             " MiB memory limit (raise it with --max-memory)",
                         path);
    }
    if (native && components == 1) {
        auto volume = Volume::create(geometry, *native, maxBytes);
        if (!volume)
            return withPath(std::move(volume).error(), path);
        LUCENT_CHECK(volume->bytes().size() == *bytes);
        LUCENT_TRY(fill(volume->bytes()));
        if (bigEndian != (std::endian::native == std::endian::big)) {
            swapBytesInPlace(volume->bytes(), elementSize(type));
        }
        return volume;
    }
    std::vector<std::byte> samples(static_cast<std::size_t>(*bytes));
    LUCENT_TRY(fill(samples));
    return volumeFromSamples(geometry, type, bigEndian, samples, components, maxBytes, path);
}

std::vector<std::byte> compress(std::span<const std::byte> data, bool gzip) {
    z_stream zs{};
    LUCENT_CHECK(deflateInit2(&zs, 6, Z_DEFLATED, gzip ? 15 + 16 : 15, 8, Z_DEFAULT_STRATEGY) ==
                 Z_OK);
    constexpr std::size_t kChunk = 1u << 26;
    std::vector<std::byte> out;
    out.reserve(data.size() / 2 + 1024);
    std::vector<std::byte> buf(1u << 20);
    std::size_t offset = 0;
    int rc = Z_OK;
    do {
        const std::size_t take = std::min(kChunk, data.size() - offset);
        zs.next_in = reinterpret_cast<Bytef*>(const_cast<std::byte*>(data.data() + offset));
        zs.avail_in = static_cast<uInt>(take);
        offset += take;
        const int flush = offset == data.size() ? Z_FINISH : Z_NO_FLUSH;
        do {
            zs.next_out = reinterpret_cast<Bytef*>(buf.data());
            zs.avail_out = static_cast<uInt>(buf.size());
            rc = ::deflate(&zs, flush);
            LUCENT_CHECK(rc != Z_STREAM_ERROR);
            out.insert(out.end(), buf.begin(),
                       buf.begin() + static_cast<std::ptrdiff_t>(buf.size() - zs.avail_out));
        } while (zs.avail_out == 0);
    } while (rc != Z_STREAM_END);
    deflateEnd(&zs);
    return out;
}

// --- detached data files ------------------------------------------------------------------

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

Result<std::vector<std::byte>> readDataFile(const fs::path& file,
                                            std::uint64_t maxBytes,
                                            const DataFileRules& rules) {
    auto size = dataFileSize(file, rules);
    if (!size)
        return std::move(size).error();
    return readFile(file, maxBytes);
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

// --- geometry -----------------------------------------------------------------------------

Result<void> geometryFromAxes(const Vec3d axes[3], VolumeGeometry& geometry, const fs::path& path) {
    Vec3d columns[3];
    for (int a = 0; a < 3; ++a) {
        const double norm = length(axes[a]);
        if (!std::isfinite(norm) || !(norm > 0)) {
            return makeError(ErrorCode::InvalidFormat,
                             "axis " + std::to_string(a) + " direction (" +
                                 formatDouble(axes[a].x) + "," + formatDouble(axes[a].y) + "," +
                                 formatDouble(axes[a].z) + ") must be finite and non-zero",
                             path);
        }
        LUCENT_TRY(limits::checkSpacing(norm, "spacing of axis " + std::to_string(a), path));
        geometry.spacingMm[a] = norm;
        columns[a] = axes[a] / norm;
    }
    geometry.direction = Mat3::fromColumns(columns[0], columns[1], columns[2]);
    if (!(std::abs(geometry.direction.determinant()) > 1e-6)) {
        return makeError(ErrorCode::InvalidFormat, "axis directions are parallel (singular matrix)",
                         path);
    }
    return {};
}

}  // namespace lucent::io::detail
