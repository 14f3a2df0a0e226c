// MetaImage writer: .mha (LOCAL, zlib) or .mhd + <stem>.<id>.raw (uncompressed), LPS geometry with
// %.17g numbers. TransformMatrix lists the direction matrix column by column (the i axis
// direction first), which is how itk::MetaImageIO reads it back.
#include <fcntl.h>
#include <lucent/io/file_util.h>
#include <lucent/io/metaimage.h>
#include <lucent/io/output_guard.h>
#include <lucent/io/temporaries.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <bit>
#include <cerrno>
#include <cstdio>
#include <optional>
#include <random>
#include <string>

#include "header_tokens.h"

namespace lucent::io {

namespace fs = std::filesystem;
using namespace detail;

namespace {

const char* metaTypeName(VoxelType type) {
    switch (type) {
        case VoxelType::UInt8:
            return "MET_UCHAR";
        case VoxelType::Int16:
            return "MET_SHORT";
        case VoxelType::UInt16:
            return "MET_USHORT";
        case VoxelType::Float32:
            return "MET_FLOAT";
    }
    return "MET_UCHAR";
}

const char* metaModality(const std::string& modality) {
    if (modality == "CT")
        return "MET_MOD_CT";
    if (modality == "MR")
        return "MET_MOD_MR";
    if (modality == "US")
        return "MET_MOD_US";
    if (modality == "NM")
        return "MET_MOD_NM";
    return nullptr;
}

std::string numbersText(std::initializer_list<double> values) {
    std::string s;
    for (double v : values) {
        if (!s.empty())
            s += ' ';
        s += formatDouble(v);
    }
    return s;
}

bool endsWith(const std::string& s, std::string_view suffix) {
    return s.size() >= suffix.size() &&
           s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// "<stem>.<16 hex digits>.raw": a data file name unique to one write of "<stem>.mhd".
fs::path uniqueDataPath(const fs::path& header) {
    static std::atomic<std::uint64_t> counter{0};
    std::random_device random;
    const std::uint64_t id = (std::uint64_t(random()) << 32) ^ random() ^
                             (std::uint64_t(::getpid()) << 20) ^ counter.fetch_add(1);
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(id));
    fs::path p = header;
    p.replace_filename(header.stem().string() + "." + hex + ".raw");
    return p;
}

// Serialises the renames of concurrent writers of one folder (flock on the folder itself, so
// no lock file is left behind). Released when destroyed.
class FolderLock {
public:
    explicit FolderLock(const fs::path& folder)
        : fd_(::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
        if (fd_ >= 0) {
            while (::flock(fd_, LOCK_EX) != 0 && errno == EINTR) {
            }
        }
    }
    ~FolderLock() {
        if (fd_ >= 0)
            ::close(fd_);
    }
    FolderLock(const FolderLock&) = delete;
    FolderLock& operator=(const FolderLock&) = delete;

private:
    int fd_;
};

// A .mhd header and its data as a pair that can never mismatch: the data goes to a name unique
// to this write, the header naming it replaces the old header in one rename, and only then is
// the old header's data file removed (when it is one of ours). A reader, a concurrent writer or
// an interruption at any point finds either the old pair or the new one.
Result<void> writeDetachedPair(const fs::path& path,
                               std::string header,
                               std::span<const std::byte> data) {
    const fs::path rawPath = uniqueDataPath(path);
    header += "ElementDataFile = " + rawPath.filename().string() + "\n";
    LUCENT_ASSIGN_OR_RETURN(AtomicFile raw, AtomicFile::create(rawPath));
    LUCENT_ASSIGN_OR_RETURN(AtomicFile mhd, AtomicFile::create(path));
    if (mhd.direct())
        return makeError(ErrorCode::InvalidArgument, "a .mhd header must be a regular file", path);
    raw.write(data);
    mhd.write(header);
    LUCENT_TRY(raw.finish());
    LUCENT_TRY(mhd.finish());

    const FolderLock lock(path.parent_path());
    std::optional<fs::path> oldData;
    if (auto old = detachedDataFiles(path);
        old && old->size() == 1 && isMetaImageDataFileOf(path, old->front()))
        oldData = old->front();
    // Until the header names it, an interruption must remove the new data file too.
    const int slot = registerTemporary(rawPath);
    if (auto renamed = raw.commit(); !renamed) {
        unregisterTemporary(slot);
        return renamed;
    }
    auto committed = mhd.commit();
    unregisterTemporary(slot);
    if (!committed) {
        ::unlink(rawPath.c_str());
        return committed;
    }
    if (oldData && *oldData != rawPath)
        ::unlink(oldData->c_str());
    return {};
}

}  // namespace

Result<void> writeMetaImage(const Volume& volume, const fs::path& path) {
    const VolumeGeometry& g = volume.geometry();
    LUCENT_TRY(withPath(g.validate(), path));
    const std::string name = toLower(path.filename().string());
    const bool detached = endsWith(name, ".mhd");
    if (!detached && !endsWith(name, ".mha")) {
        return makeError(ErrorCode::InvalidArgument, "MetaImage output must end in .mha or .mhd",
                         path);
    }
    const bool msb = std::endian::native == std::endian::big;
    const Mat3& d = g.direction;
    std::vector<std::byte> compressed;
    if (!detached)
        compressed = deflate(volume.bytes(), CompressFormat::Zlib);

    std::string header = "ObjectType = Image\nNDims = 3\nBinaryData = True\n";
    header += std::string("BinaryDataByteOrderMSB = ") + (msb ? "True" : "False") + "\n";
    header += std::string("ElementByteOrderMSB = ") + (msb ? "True" : "False") + "\n";
    header += std::string("CompressedData = ") + (detached ? "False" : "True") + "\n";
    if (!detached)
        header += "CompressedDataSize = " + std::to_string(compressed.size()) + "\n";
    header += "TransformMatrix = " +
              numbersText({d.m[0][0], d.m[1][0], d.m[2][0], d.m[0][1], d.m[1][1], d.m[2][1],
                           d.m[0][2], d.m[1][2], d.m[2][2]}) +
              "\n";
    header += "Offset = " + numbersText({g.originMm.x, g.originMm.y, g.originMm.z}) + "\n";
    header += "CenterOfRotation = 0 0 0\n";
    header +=
        "ElementSpacing = " + numbersText({g.spacingMm.x, g.spacingMm.y, g.spacingMm.z}) + "\n";
    header += "DimSize = " + std::to_string(g.dims.x) + " " + std::to_string(g.dims.y) + " " +
              std::to_string(g.dims.z) + "\n";
    if (const char* modality = metaModality(volume.info().modality)) {
        header += std::string("Modality = ") + modality + "\n";
    }
    header += std::string("ElementType = ") + metaTypeName(volume.type()) + "\n";

    if (!detached) {
        header += "ElementDataFile = LOCAL\n";
        LUCENT_ASSIGN_OR_RETURN(AtomicFile file, AtomicFile::create(path));
        file.write(header);
        file.write(compressed);
        return file.commit();
    }
    return writeDetachedPair(path, header, volume.bytes());
}

}  // namespace lucent::io
