// writeDicomSeries: one CT or MR image file per k slice, built element by element with GDCM
// (Explicit VR Little Endian), each written to a temporary name and renamed into place.
#include <gdcmFile.h>
#include <gdcmUIDGenerator.h>
#include <gdcmWriter.h>
#include <lucent/io/atomic_folder.h>
#include <lucent/io/dicom.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "io/dicom_internal.h"

namespace lucent::io {

namespace fs = std::filesystem;

namespace {

// DS values are at most 16 characters (PS3.5 6.2).
std::string decimalString(double v) {
    if (std::abs(v) < 1e-12)
        v = 0;
    char buf[64];
    for (int precision = 12; precision >= 4; --precision) {
        std::snprintf(buf, sizeof(buf), "%.*g", precision, v);
        if (std::strlen(buf) <= 16)
            break;
    }
    return buf;
}

std::string decimals(std::initializer_list<double> values) {
    std::string s;
    for (double v : values) {
        if (!s.empty())
            s.push_back('\\');
        s.append(decimalString(v));
    }
    return s;
}

void putString(
    gdcm::DataSet& ds, std::uint16_t g, std::uint16_t e, gdcm::VR vr, std::string value) {
    // Values have even length: UI pads with NUL, the other text VRs with a space.
    if (value.size() % 2)
        value.push_back(vr == gdcm::VR::UI ? '\0' : ' ');
    gdcm::DataElement de(gdcm::Tag(g, e));
    de.SetVR(vr);
    de.SetByteValue(value.data(), gdcm::VL(std::uint32_t(value.size())));
    ds.Replace(de);
}

void putUShort(gdcm::DataSet& ds, std::uint16_t g, std::uint16_t e, std::uint16_t value) {
    gdcm::DataElement de(gdcm::Tag(g, e));
    de.SetVR(gdcm::VR::US);
    char bytes[2] = {char(value & 0xff), char(value >> 8)};
    de.SetByteValue(bytes, 2);
    ds.Replace(de);
}

// How the volume's physical values map to the stored integers: v = stored * slope + intercept.
struct StoredMapping {
    int bits = 16;
    bool isSigned = true;
    double slope = 1;
    double intercept = 0;
};

StoredMapping chooseMapping(const Volume& volume) {
    StoredMapping m;
    const ValueRange r = volume.range();
    switch (volume.type()) {
        case VoxelType::UInt8:
            m.bits = 8;
            m.isSigned = false;
            return m;
        case VoxelType::UInt16:
            m.isSigned = false;
            return m;
        case VoxelType::Int16:
            return m;
        case VoxelType::Float32:
            break;
    }
    bool integral = true;
    for (float v : volume.voxels<float>()) {
        if (std::isfinite(v) && v != std::floor(v)) {
            integral = false;
            break;
        }
    }
    if (integral && r.min >= -32768 && r.max <= 32767)
        return m;
    if (r.max > r.min) {
        m.slope = (r.max - r.min) / 65534.0;
        m.intercept = 0.5 * (r.max + r.min);
    } else {
        m.intercept = r.min;
    }
    return m;
}

std::vector<char> slicePixels(const Volume& volume, std::int64_t k, const StoredMapping& m) {
    const std::int64_t nx = volume.dims().x, ny = volume.dims().y;
    const std::size_t bytes = std::size_t(m.bits / 8);
    std::vector<char> out(std::size_t(nx * ny) * bytes);
    for (std::int64_t j = 0; j < ny; ++j) {
        for (std::int64_t i = 0; i < nx; ++i) {
            double v = volume.value(i, j, k);
            if (!std::isfinite(v))
                v = m.intercept;
            const double s = std::nearbyint((v - m.intercept) / m.slope);
            char* p = out.data() + std::size_t(j * nx + i) * bytes;
            if (m.bits == 8) {
                p[0] = char(std::uint8_t(std::clamp(s, 0.0, 255.0)));
            } else if (m.isSigned) {
                const auto x = std::uint16_t(std::int16_t(std::clamp(s, -32768.0, 32767.0)));
                p[0] = char(x & 0xff);
                p[1] = char(x >> 8);
            } else {
                const auto x = std::uint16_t(std::clamp(s, 0.0, 65535.0));
                p[0] = char(x & 0xff);
                p[1] = char(x >> 8);
            }
        }
    }
    return out;
}

// "IM00001.dcm": the names writeDicomSeries gives.
bool isSeriesFileName(const std::string& name) {
    return name.size() == 11 && name.compare(0, 2, "IM") == 0 && name.compare(7, 4, ".dcm") == 0 &&
           name.find_first_not_of("0123456789", 2) == 7;
}

}  // namespace

Result<void> writeDicomSeries(const Volume& volume, const fs::path& directory) {
    dicom::quietGdcm();
    const VolumeGeometry& g = volume.geometry();
    LUCENT_TRY(g.validate());
    if (g.dims.x > 65535 || g.dims.y > 65535 || volume.voxelCount() == 0) {
        return makeError(ErrorCode::InvalidArgument, "slice size does not fit DICOM Rows/Columns",
                         directory);
    }
    // A fresh folder swapped in at the end: no partial series, and no stale slice of an
    // earlier series left to merge into this one. Only an earlier Lucent series is replaced.
    LUCENT_ASSIGN_OR_RETURN(AtomicFolder folder, AtomicFolder::create(directory, isSeriesFileName));
    std::error_code ec;

    const bool ct = volume.info().modality == "CT";
    const std::string sopClass = ct ? "1.2.840.10008.5.1.4.1.1.2" : "1.2.840.10008.5.1.4.1.1.4";
    const StoredMapping m = chooseMapping(volume);
    gdcm::UIDGenerator uids;
    const std::string study = uids.Generate();
    const std::string series = uids.Generate();
    const std::string frame = uids.Generate();
    const Vec3d row = g.direction.col(0), col = g.direction.col(1);
    const Affine3 worldFromIndex = g.worldFromIndex();

    for (std::int64_t k = 0; k < g.dims.z; ++k) {
        gdcm::Writer writer;
        gdcm::File& file = writer.GetFile();
        file.GetHeader().SetDataSetTransferSyntax(gdcm::TransferSyntax::ExplicitVRLittleEndian);
        gdcm::DataSet& ds = file.GetDataSet();
        putString(ds, 0x0008, 0x0016, gdcm::VR::UI, sopClass);
        putString(ds, 0x0008, 0x0018, gdcm::VR::UI, uids.Generate());
        putString(ds, 0x0008, 0x0060, gdcm::VR::CS, ct ? "CT" : "MR");
        putString(ds, 0x0008, 0x103e, gdcm::VR::LO,
                  volume.info().seriesDescription.empty()
                      ? "lucent"
                      : volume.info().seriesDescription.substr(0, 64));
        putString(ds, 0x0010, 0x0010, gdcm::VR::PN, "");
        putString(ds, 0x0010, 0x0020, gdcm::VR::LO, "");
        putString(ds, 0x0018, 0x0050, gdcm::VR::DS, decimalString(g.spacingMm.z));
        putString(ds, 0x0020, 0x000d, gdcm::VR::UI, study);
        putString(ds, 0x0020, 0x000e, gdcm::VR::UI, series);
        putString(ds, 0x0020, 0x0011, gdcm::VR::IS, "1");
        putString(ds, 0x0020, 0x0013, gdcm::VR::IS, std::to_string(k + 1));
        const Vec3d p = worldFromIndex.apply({0, 0, double(k)});
        putString(ds, 0x0020, 0x0032, gdcm::VR::DS, decimals({p.x, p.y, p.z}));
        putString(ds, 0x0020, 0x0037, gdcm::VR::DS,
                  decimals({row.x, row.y, row.z, col.x, col.y, col.z}));
        putString(ds, 0x0020, 0x0052, gdcm::VR::UI, frame);
        putUShort(ds, 0x0028, 0x0002, 1);
        putString(ds, 0x0028, 0x0004, gdcm::VR::CS, "MONOCHROME2");
        putUShort(ds, 0x0028, 0x0010, std::uint16_t(g.dims.y));
        putUShort(ds, 0x0028, 0x0011, std::uint16_t(g.dims.x));
        // PixelSpacing is [between rows (j), between columns (i)].
        putString(ds, 0x0028, 0x0030, gdcm::VR::DS, decimals({g.spacingMm.y, g.spacingMm.x}));
        putUShort(ds, 0x0028, 0x0100, std::uint16_t(m.bits));
        putUShort(ds, 0x0028, 0x0101, std::uint16_t(m.bits));
        putUShort(ds, 0x0028, 0x0102, std::uint16_t(m.bits - 1));
        putUShort(ds, 0x0028, 0x0103, m.isSigned ? 1 : 0);
        putString(ds, 0x0028, 0x1052, gdcm::VR::DS, decimalString(m.intercept));
        putString(ds, 0x0028, 0x1053, gdcm::VR::DS, decimalString(m.slope));
        const std::vector<char> pixels = slicePixels(volume, k, m);
        gdcm::DataElement pd(gdcm::Tag(0x7fe0, 0x0010));
        pd.SetVR(m.bits == 8 ? gdcm::VR::OB : gdcm::VR::OW);
        pd.SetByteValue(pixels.data(), gdcm::VL(std::uint32_t(pixels.size())));
        ds.Replace(pd);

        char name[32];
        std::snprintf(name, sizeof(name), "IM%05lld.dcm", static_cast<long long>(k + 1));
        const fs::path target = folder.path() / name;
        writer.SetFileName(target.string().c_str());
        if (!writer.Write())
            return makeError(ErrorCode::Io, "cannot write DICOM file", directory / name);
    }
    return folder.commit();
}

}  // namespace lucent::io
