#include <lucent/io/file_util.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <system_error>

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

void swapBytesInPlace(std::span<std::byte> data, std::size_t elementSize) {
    if (elementSize <= 1)
        return;
    for (std::size_t i = 0; i + elementSize <= data.size(); i += elementSize) {
        std::reverse(data.begin() + static_cast<std::ptrdiff_t>(i),
                     data.begin() + static_cast<std::ptrdiff_t>(i + elementSize));
    }
}

}  // namespace lucent::io
