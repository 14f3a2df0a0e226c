// NIfTI writer: one .nii file (gzip when the name ends in .nii.gz), host byte order, sform and
// qform both set with code 1 (scanner anatomical), scl_slope 1 / scl_inter 0.
//
// Version choice: NIfTI-1 stores the affine as float32, which cannot hold most origins to
// 1e-6 mm (a float32 ULP at 100 mm is 7.6e-6 mm). We write NIfTI-1 (the most widely read
// form) when the geometry decoded back from its float32 sform matches the volume's geometry to
// kFloat32Tolerance, and NIfTI-2 (float64 fields) otherwise, so a round trip always keeps the
// geometry. Volumes that came from NIfTI-1 files hold float32-exact values and stay NIfTI-1.
#include <lucent/io/file_util.h>
#include <lucent/io/nifti.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "nifti_format.h"

namespace lucent::io {

namespace fs = std::filesystem;
using namespace nifti;

namespace {

constexpr double kFloat32Tolerance = 1e-7;  // mm for origin/spacing, unitless for direction

class FieldWriter {
public:
    explicit FieldWriter(std::size_t size) : bytes_(size) {}
    template <class T>
    void put(std::size_t offset, T v) {
        std::memcpy(bytes_.data() + offset, &v, sizeof(T));
    }
    void putText(std::size_t offset, const char* text, std::size_t n) {
        std::memcpy(bytes_.data() + offset, text, n);
    }
    std::vector<std::byte>& bytes() { return bytes_; }

private:
    std::vector<std::byte> bytes_;
};

int datatypeOf(VoxelType type) {
    switch (type) {
        case VoxelType::UInt8:
            return kUInt8;
        case VoxelType::Int16:
            return kInt16;
        case VoxelType::UInt16:
            return kUInt16;
        case VoxelType::Float32:
            return kFloat32;
    }
    return kFloat32;
}

bool close(const Vec3d& a, const Vec3d& b) {
    return std::abs(a.x - b.x) <= kFloat32Tolerance && std::abs(a.y - b.y) <= kFloat32Tolerance &&
           std::abs(a.z - b.z) <= kFloat32Tolerance;
}

// True if the float32 sform reproduces the geometry (see the comment at the top).
bool float32HoldsGeometry(const VolumeGeometry& g) {
    RasAffine ras = rasAffineFromGeometry(g);
    for (auto& row : ras) {
        for (double& v : row) v = static_cast<double>(static_cast<float>(v));
    }
    auto back = geometryFromRasAffine(ras, g.dims);
    if (!back)
        return false;
    if (!close(back->originMm, g.originMm) || !close(back->spacingMm, g.spacingMm))
        return false;
    for (int c = 0; c < 3; ++c) {
        if (!close(back->direction.col(c), g.direction.col(c)))
            return false;
    }
    return true;
}

struct Qform {
    double b = 0, c = 0, d = 0;
    double qfac = 1;
};

// Quaternion of the rotation nearest the RAS direction (Gram-Schmidt; a left-handed frame
// flips the k axis and sets qfac = -1), converted as in nifti1.h's quaternion formula.
Qform qformOf(const Mat3& rasDirection) {
    Vec3d c0 = normalize(rasDirection.col(0));
    Vec3d c1 = normalize(rasDirection.col(1) - c0 * dot(c0, rasDirection.col(1)));
    Vec3d c2 = cross(c0, c1);
    Qform q;
    if (dot(c2, rasDirection.col(2)) < 0) {
        q.qfac = -1;  // stored columns are (c0, c1, -c2); the rotation is (c0, c1, c2)
    }
    const Mat3 r = Mat3::fromColumns(c0, c1, c2);
    const auto& m = r.m;
    double a = m[0][0] + m[1][1] + m[2][2] + 1;
    double b = 0, c = 0, d = 0;
    if (a > 0.5) {
        a = 0.5 * std::sqrt(a);
        b = 0.25 * (m[2][1] - m[1][2]) / a;
        c = 0.25 * (m[0][2] - m[2][0]) / a;
        d = 0.25 * (m[1][0] - m[0][1]) / a;
    } else {
        const double xd = 1 + m[0][0] - (m[1][1] + m[2][2]);
        const double yd = 1 + m[1][1] - (m[0][0] + m[2][2]);
        const double zd = 1 + m[2][2] - (m[0][0] + m[1][1]);
        if (xd > 1) {
            b = 0.5 * std::sqrt(xd);
            c = 0.25 * (m[0][1] + m[1][0]) / b;
            d = 0.25 * (m[0][2] + m[2][0]) / b;
            a = 0.25 * (m[2][1] - m[1][2]) / b;
        } else if (yd > 1) {
            c = 0.5 * std::sqrt(yd);
            b = 0.25 * (m[0][1] + m[1][0]) / c;
            d = 0.25 * (m[1][2] + m[2][1]) / c;
            a = 0.25 * (m[0][2] - m[2][0]) / c;
        } else {
            d = 0.5 * std::sqrt(zd);
            b = 0.25 * (m[0][2] + m[2][0]) / d;
            c = 0.25 * (m[1][2] + m[2][1]) / d;
            a = 0.25 * (m[1][0] - m[0][1]) / d;
        }
        if (a < 0) {
            b = -b;
            c = -c;
            d = -d;
        }
    }
    q.b = b;
    q.c = c;
    q.d = d;
    return q;
}

// Both versions share the field list; Float/Dim/Code are the version's field types.
template <class Float, class Dim, class Code>
void putGeometry(FieldWriter& w,
                 const Volume& volume,
                 std::size_t dimOff,
                 std::size_t pixOff,
                 std::size_t slopeOff,
                 std::size_t qcodeOff,
                 std::size_t quatOff,
                 std::size_t srowOff) {
    const VolumeGeometry& g = volume.geometry();
    const RasAffine ras = rasAffineFromGeometry(g);
    Mat3 rasDirection = g.direction;
    for (int c = 0; c < 3; ++c) {
        rasDirection.m[0][c] = -rasDirection.m[0][c];
        rasDirection.m[1][c] = -rasDirection.m[1][c];
    }
    const Qform q = qformOf(rasDirection);

    const Dim dim[8] = {3,
                        static_cast<Dim>(g.dims.x),
                        static_cast<Dim>(g.dims.y),
                        static_cast<Dim>(g.dims.z),
                        1,
                        1,
                        1,
                        1};
    const double pixdim[8] = {q.qfac, g.spacingMm.x, g.spacingMm.y, g.spacingMm.z, 0, 0, 0, 0};
    for (int i = 0; i < 8; ++i) {
        w.put<Dim>(dimOff + i * sizeof(Dim), dim[i]);
        w.put<Float>(pixOff + i * sizeof(Float), static_cast<Float>(pixdim[i]));
    }
    w.put<Float>(slopeOff, Float(1));
    w.put<Float>(slopeOff + sizeof(Float), Float(0));
    w.put<Code>(qcodeOff, Code(1));
    w.put<Code>(qcodeOff + sizeof(Code), Code(1));
    const double quat[6] = {q.b, q.c, q.d, ras[0][3], ras[1][3], ras[2][3]};
    for (int i = 0; i < 6; ++i)
        w.put<Float>(quatOff + i * sizeof(Float), static_cast<Float>(quat[i]));
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 4; ++c) {
            w.put<Float>(srowOff + (r * 4 + c) * sizeof(Float), static_cast<Float>(ras[r][c]));
        }
    }
}

std::vector<std::byte> headerFor(const Volume& volume, int version) {
    // Header plus the 4-byte extension flag (all zero: no extensions); voxels follow.
    const std::size_t headerBytes = version == 1 ? kNifti1HeaderBytes : kNifti2HeaderBytes;
    FieldWriter w(headerBytes + 4);
    const auto datatype = static_cast<std::int16_t>(datatypeOf(volume.type()));
    const auto bitpix = static_cast<std::int16_t>(8 * bytesPerVoxel(volume.type()));
    static constexpr char kDescrip[] = "Lucent";
    if (version == 1) {
        w.put<std::int32_t>(n1::kSizeofHdr, kNifti1HeaderBytes);
        putGeometry<float, std::int16_t, std::int16_t>(w, volume, n1::kDim, n1::kPixdim,
                                                       n1::kSclSlope, n1::kQformCode, n1::kQuaternB,
                                                       n1::kSrowX);
        w.put<std::int16_t>(n1::kDatatype, datatype);
        w.put<std::int16_t>(n1::kBitpix, bitpix);
        w.put<float>(n1::kVoxOffset, static_cast<float>(headerBytes + 4));
        w.put<std::uint8_t>(n1::kXyztUnits, 2);  // NIFTI_UNITS_MM
        w.putText(n1::kDescrip, kDescrip, sizeof(kDescrip));
        w.putText(n1::kMagic, "n+1", 4);
    } else {
        w.put<std::int32_t>(n2::kSizeofHdr, kNifti2HeaderBytes);
        w.putText(n2::kMagic, "n+2\0\r\n\032\n", 8);
        putGeometry<double, std::int64_t, std::int32_t>(w, volume, n2::kDim, n2::kPixdim,
                                                        n2::kSclSlope, n2::kQformCode,
                                                        n2::kQuaternB, n2::kSrowX);
        w.put<std::int16_t>(n2::kDatatype, datatype);
        w.put<std::int16_t>(n2::kBitpix, bitpix);
        w.put<std::int64_t>(n2::kVoxOffset, static_cast<std::int64_t>(headerBytes + 4));
        w.put<std::int32_t>(n2::kXyztUnits, 2);
        w.putText(n2::kDescrip, kDescrip, sizeof(kDescrip));
    }
    return std::move(w.bytes());
}

bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() &&
           s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

Result<void> writeNifti(const Volume& volume, const fs::path& path) {
    const std::string name = path.filename().string();
    const bool gzip = endsWith(name, ".nii.gz");
    if (!gzip && !endsWith(name, ".nii")) {
        return makeError(ErrorCode::InvalidArgument, "NIfTI output must end in .nii or .nii.gz",
                         path);
    }
    if (auto valid = volume.geometry().validate(); !valid) {
        return makeError(valid.error().code, "cannot write: " + valid.error().message, path);
    }
    // NIfTI-1 dims are int16: larger volumes need NIfTI-2 whatever the geometry.
    const bool dimsFitInt16 =
        volume.dims().x <= 32767 && volume.dims().y <= 32767 && volume.dims().z <= 32767;
    const int version = dimsFitInt16 && float32HoldsGeometry(volume.geometry()) ? 1 : 2;
    const std::vector<std::byte> header = headerFor(volume, version);

    LUCENT_ASSIGN_OR_RETURN(AtomicFile file, AtomicFile::create(path));
    if (gzip) {
        std::vector<std::byte> whole;
        whole.reserve(header.size() + volume.bytes().size());
        whole.insert(whole.end(), header.begin(), header.end());
        whole.insert(whole.end(), volume.bytes().begin(), volume.bytes().end());
        file.write(deflate(whole, CompressFormat::Gzip));
    } else {
        file.write(header);
        file.write(volume.bytes());
    }
    return file.commit();
}

}  // namespace lucent::io
