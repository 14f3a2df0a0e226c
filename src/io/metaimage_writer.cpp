// MetaImage writer: .mha (LOCAL, zlib) or .mhd + .raw (uncompressed), LPS geometry with
// %.17g numbers. TransformMatrix lists the direction matrix column by column (the i axis
// direction first), which is how itk::MetaImageIO reads it back.
#include <lucent/io/file_util.h>
#include <lucent/io/metaimage.h>

#include <bit>
#include <string>

#include "text_header.h"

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

}  // namespace

Result<void> writeMetaImage(const Volume& volume, const fs::path& path) {
    const VolumeGeometry& g = volume.geometry();
    if (auto ok = g.validate(); !ok)
        return withPath(ok.error(), path);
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
        compressed = compress(volume.bytes(), /*gzip=*/false);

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
        auto file = AtomicFile::create(path);
        if (!file)
            return std::move(file).error();
        file->write(header);
        file->write(compressed);
        return file->commit();
    }
    fs::path rawPath = path;
    rawPath.replace_extension(".raw");
    header += "ElementDataFile = " + rawPath.filename().string() + "\n";
    auto raw = AtomicFile::create(rawPath);
    if (!raw)
        return std::move(raw).error();
    auto mhd = AtomicFile::create(path);
    if (!mhd)
        return std::move(mhd).error();
    raw->write(volume.bytes());
    mhd->write(header);
    // The data first, so a reader never finds a header whose data file is missing or stale.
    LUCENT_TRY(raw->commit());
    return mhd->commit();
}

}  // namespace lucent::io
