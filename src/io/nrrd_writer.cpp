// NRRD writer: attached header + gzip data in LPS space, geometry printed with %.17g so a
// read-back reproduces every double exactly (up to the spacing = |column| rounding).
#include <lucent/io/file_util.h>
#include <lucent/io/nrrd.h>

#include <bit>
#include <string>

#include "header_tokens.h"

namespace lucent::io {

namespace fs = std::filesystem;
using namespace detail;

namespace {

const char* nrrdTypeName(VoxelType type) {
    switch (type) {
        case VoxelType::UInt8:
            return "uint8";
        case VoxelType::Int16:
            return "int16";
        case VoxelType::UInt16:
            return "uint16";
        case VoxelType::Float32:
            return "float";
    }
    return "uint8";
}

std::string vectorText(const Vec3d& v) {
    return "(" + formatDouble(v.x) + "," + formatDouble(v.y) + "," + formatDouble(v.z) + ")";
}

}  // namespace

Result<void> writeNrrd(const Volume& volume, const fs::path& path) {
    const VolumeGeometry& g = volume.geometry();
    LUCENT_TRY(withPath(g.validate(), path));
    std::string header = "NRRD0004\n# Written by Lucent\n";
    header += std::string("type: ") + nrrdTypeName(volume.type()) + "\n";
    header += "dimension: 3\n";
    header += "space: left-posterior-superior\n";
    header += "sizes: " + std::to_string(g.dims.x) + " " + std::to_string(g.dims.y) + " " +
              std::to_string(g.dims.z) + "\n";
    header += "space directions:";
    for (int a = 0; a < 3; ++a) header += " " + vectorText(g.direction.col(a) * g.spacingMm[a]);
    header += "\n";
    header += "kinds: domain domain domain\n";
    if (bytesPerVoxel(volume.type()) > 1) {
        header += std::string("endian: ") +
                  (std::endian::native == std::endian::big ? "big" : "little") + "\n";
    }
    header += "encoding: gzip\n";
    header += "space origin: " + vectorText(g.originMm) + "\n";
    if (!volume.info().modality.empty())
        header += "modality:=" + volume.info().modality + "\n";
    header += "\n";

    LUCENT_ASSIGN_OR_RETURN(AtomicFile file, AtomicFile::create(path));
    file.write(header);
    file.write(deflate(volume.bytes(), CompressFormat::Gzip));
    return file.commit();
}

}  // namespace lucent::io
