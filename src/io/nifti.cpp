// NIfTI-1 / NIfTI-2 reader (.nii, .nii.gz, .hdr/.img pairs), written from the public standards
// (nifti1.h and nifti2.h of the NIfTI Data Format Working Group).
//
// - Byte order is detected from sizeof_hdr (348 or 540, possibly byte-swapped); gzip by magic.
// - Only the first 3D volume is read; further volumes (dim[4..7]) give a warning.
// - Orientation: sform when sform_code > 0, else qform when qform_code > 0, else "method 1"
//   (pixdim scaling only, axes taken as RAS). The RAS affine is converted to LPS.
// - Values: scl_slope/scl_inter applied (slope 0 or non-finite means no scaling); integer
//   results that fit uint8/int16/uint16 keep an integer type, everything else becomes float32
//   (the shared sample conversion of samples.h, TypeChoice::Physical, run chunk by chunk).
#include <lucent/io/file_util.h>
#include <lucent/io/inflate.h>
#include <lucent/io/nifti.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "header_tokens.h"
#include "nifti_format.h"
#include "reader_limits.h"
#include "samples.h"

namespace lucent::io {

namespace fs = std::filesystem;
using namespace nifti;

namespace nifti {

Result<VolumeGeometry> geometryFromRasAffine(const RasAffine& ras, const Vec3i& dims) {
    for (const auto& row : ras) {
        for (double v : row) {
            if (!std::isfinite(v)) {
                return makeError(ErrorCode::InvalidFormat,
                                 "sform (srow_x/y/z) holds a non-finite value");
            }
        }
    }
    VolumeGeometry g;
    g.dims = dims;
    // LPS = diag(-1, -1, 1) * RAS.
    const double sign[3] = {-1, -1, 1};
    for (int c = 0; c < 3; ++c) {
        const Vec3d column{sign[0] * ras[0][c], sign[1] * ras[1][c], sign[2] * ras[2][c]};
        const double norm = length(column);
        if (!(norm > 0) || !std::isfinite(norm)) {
            return makeError(ErrorCode::InvalidFormat, "sform column " + std::to_string(c) +
                                                           " is zero (voxel axis has no size)");
        }
        g.spacingMm[c] = norm;
        g.direction.setCol(c, column / norm);
    }
    g.originMm = {sign[0] * ras[0][3], sign[1] * ras[1][3], sign[2] * ras[2][3]};
    return g;
}

RasAffine rasAffineFromGeometry(const VolumeGeometry& g) {
    RasAffine ras{};
    const double sign[3] = {-1, -1, 1};
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) ras[r][c] = sign[r] * g.direction.m[r][c] * g.spacingMm[c];
        ras[r][3] = sign[r] * g.originMm[r];
    }
    return ras;
}

}  // namespace nifti

namespace {

// Everything the reader uses from either header version, widened to 64 bits / double.
struct Header {
    int version = 1;
    bool swapped = false;
    bool pair = false;  // "ni1"/"ni2": voxels live in a separate .img file
    std::array<std::int64_t, 8> dim{};
    int datatype = 0;
    int bitpix = 0;
    std::array<double, 8> pixdim{};
    double voxOffset = 0;
    double sclSlope = 0;
    double sclInter = 0;
    int qformCode = 0;
    int sformCode = 0;
    double quaternB = 0, quaternC = 0, quaternD = 0;
    Vec3d qoffset;
    RasAffine srow{};
};

// Reads fixed-width fields at byte offsets, swapping when the file's byte order differs.
class FieldReader {
public:
    FieldReader(std::span<const std::byte> data, bool swapped) : data_(data), swapped_(swapped) {}
    template <class T>
    T get(std::size_t offset) const {
        unsigned char raw[sizeof(T)];
        std::memcpy(raw, data_.data() + offset, sizeof(T));
        if (swapped_)
            std::reverse(raw, raw + sizeof(T));
        T v;
        std::memcpy(&v, raw, sizeof(T));
        return v;
    }

private:
    std::span<const std::byte> data_;
    bool swapped_;
};

std::int32_t rawInt32(std::span<const std::byte> data, bool swapped) {
    return FieldReader(data, swapped).get<std::int32_t>(0);
}

Error fail(ErrorCode code, std::string message, const fs::path& path) {
    return makeError(code, std::move(message), path);
}

template <class Float, class Int, class Code>
void readCommon(const FieldReader& f,
                Header& h,
                std::size_t dimOff,
                std::size_t pixOff,
                std::size_t slopeOff,
                std::size_t qcodeOff,
                std::size_t quatOff,
                std::size_t srowOff) {
    for (int i = 0; i < 8; ++i) {
        h.dim[i] = static_cast<std::int64_t>(f.get<Int>(dimOff + i * sizeof(Int)));
        h.pixdim[i] = static_cast<double>(f.get<Float>(pixOff + i * sizeof(Float)));
    }
    h.sclSlope = static_cast<double>(f.get<Float>(slopeOff));
    h.sclInter = static_cast<double>(f.get<Float>(slopeOff + sizeof(Float)));
    h.qformCode = static_cast<int>(f.get<Code>(qcodeOff));
    h.sformCode = static_cast<int>(f.get<Code>(qcodeOff + sizeof(Code)));
    double q[6];
    for (int i = 0; i < 6; ++i)
        q[i] = static_cast<double>(f.get<Float>(quatOff + i * sizeof(Float)));
    h.quaternB = q[0];
    h.quaternC = q[1];
    h.quaternD = q[2];
    h.qoffset = {q[3], q[4], q[5]};
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 4; ++c) {
            h.srow[r][c] = static_cast<double>(f.get<Float>(srowOff + (r * 4 + c) * sizeof(Float)));
        }
    }
}

Result<Header> parseHeader(std::span<const std::byte> data, const fs::path& path) {
    if (data.size() < 4)
        return fail(ErrorCode::Truncated, "file too short for a NIfTI header", path);
    Header h;
    const std::int32_t little = rawInt32(data, !hostIsLittleEndian());
    const std::int32_t big = rawInt32(data, hostIsLittleEndian());
    std::int32_t sizeofHdr = 0;
    if (little == kNifti1HeaderBytes || little == kNifti2HeaderBytes) {
        sizeofHdr = little;
        h.swapped = !hostIsLittleEndian();
    } else if (big == kNifti1HeaderBytes || big == kNifti2HeaderBytes) {
        sizeofHdr = big;
        h.swapped = hostIsLittleEndian();
    } else {
        return fail(
            ErrorCode::InvalidFormat,
            "sizeof_hdr=" + std::to_string(little) + ", expected 348 (NIfTI-1) or 540 (NIfTI-2)",
            path);
    }
    h.version = sizeofHdr == kNifti1HeaderBytes ? 1 : 2;
    if (data.size() < static_cast<std::size_t>(sizeofHdr)) {
        return fail(ErrorCode::Truncated,
                    "file of " + std::to_string(data.size()) + " bytes is shorter than its " +
                        std::to_string(sizeofHdr) + "-byte NIfTI-" + std::to_string(h.version) +
                        " header",
                    path);
    }
    const FieldReader f(data, h.swapped);
    const char* magic =
        reinterpret_cast<const char*>(data.data()) + (h.version == 1 ? n1::kMagic : n2::kMagic);
    const char v = h.version == 1 ? '1' : '2';
    if (magic[0] == 'n' && (magic[1] == '+' || magic[1] == 'i') && magic[2] == v &&
        magic[3] == '\0') {
        h.pair = magic[1] == 'i';
    } else if (h.version == 1) {
        return fail(ErrorCode::Unsupported,
                    "no NIfTI magic \"n+1\"/\"ni1\" at byte 344 (an ANALYZE 7.5 header?)", path);
    } else {
        return fail(ErrorCode::InvalidFormat, "no NIfTI-2 magic \"n+2\"/\"ni2\" at byte 4", path);
    }
    if (h.version == 1) {
        readCommon<float, std::int16_t, std::int16_t>(f, h, n1::kDim, n1::kPixdim, n1::kSclSlope,
                                                      n1::kQformCode, n1::kQuaternB, n1::kSrowX);
        h.datatype = f.get<std::int16_t>(n1::kDatatype);
        h.bitpix = f.get<std::int16_t>(n1::kBitpix);
        h.voxOffset = f.get<float>(n1::kVoxOffset);
    } else {
        readCommon<double, std::int64_t, std::int32_t>(f, h, n2::kDim, n2::kPixdim, n2::kSclSlope,
                                                       n2::kQformCode, n2::kQuaternB, n2::kSrowX);
        h.datatype = f.get<std::int16_t>(n2::kDatatype);
        h.bitpix = f.get<std::int16_t>(n2::kBitpix);
        h.voxOffset = static_cast<double>(f.get<std::int64_t>(n2::kVoxOffset));
    }
    return h;
}

// Source sample types (what the file stores) and their sizes.
struct SourceType {
    int bytes = 0;
    const char* name = "";
};

Result<SourceType> sourceType(int datatype, const fs::path& path) {
    switch (datatype) {
        case kUInt8:
            return SourceType{1, "uint8"};
        case kInt8:
            return SourceType{1, "int8"};
        case kInt16:
            return SourceType{2, "int16"};
        case kUInt16:
            return SourceType{2, "uint16"};
        case kInt32:
            return SourceType{4, "int32"};
        case kUInt32:
            return SourceType{4, "uint32"};
        case kFloat32:
            return SourceType{4, "float32"};
        case kFloat64:
            return SourceType{8, "float64"};
        case 1:  // DT_BINARY: one bit per voxel
            return fail(ErrorCode::Unsupported, "datatype 1 (1-bit binary voxels) is not supported",
                        path);
        case kComplex64:
        case kComplex128:
        case kComplex256:
            return fail(
                ErrorCode::Unsupported,
                "complex voxels (datatype " + std::to_string(datatype) + ") are not supported",
                path);
        case kRgb24:
        case kRgba32:
            return fail(ErrorCode::Unsupported,
                        "RGB voxels (datatype " + std::to_string(datatype) + ") are not supported",
                        path);
        case kInt64:
        case kUInt64:
        case kFloat128:
            return fail(ErrorCode::Unsupported,
                        "datatype " + std::to_string(datatype) +
                            " (64-bit integer or float128) is not supported",
                        path);
        default:
            break;
    }
    return fail(ErrorCode::InvalidFormat,
                "datatype=" + std::to_string(datatype) + " is not a NIfTI datatype", path);
}

std::string dimsText(const Vec3i& d) {
    return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
}

// dims of the first volume, and the number of volumes (saturating) in dim[4..dim[0]].
struct Extent {
    Vec3i dims{1, 1, 1};
    std::uint64_t volumes = 1;
};

Result<Extent> extentOf(const Header& h, const fs::path& path) {
    const std::int64_t nd = h.dim[0];
    if (nd < 1 || nd > 7) {
        return fail(ErrorCode::InvalidFormat, "dim[0]=" + std::to_string(nd) + ", expected 1..7",
                    path);
    }
    Extent e;
    for (std::int64_t i = 1; i <= nd; ++i) {
        if (h.dim[i] <= 0) {
            return fail(
                ErrorCode::InvalidFormat,
                "dim[" + std::to_string(i) + "]=" + std::to_string(h.dim[i]) + ", expected > 0",
                path);
        }
        if (i <= 3) {
            e.dims[static_cast<int>(i - 1)] = h.dim[i];
        } else {
            const auto d = static_cast<std::uint64_t>(h.dim[i]);
            e.volumes = e.volumes > std::numeric_limits<std::uint64_t>::max() / d
                            ? std::numeric_limits<std::uint64_t>::max()
                            : e.volumes * d;
        }
    }
    return e;
}

Result<double> spacingFromPixdim(const Header& h, int axis, const fs::path& path) {
    const double p = h.pixdim[axis + 1];
    LUCENT_TRY(limits::checkSpacing(p, "pixdim[" + std::to_string(axis + 1) + "]", path));
    return p;
}

// The quaternion rotation of the qform (nifti1.h "METHOD 2"), qfac from pixdim[0].
Result<VolumeGeometry> geometryFromQform(const Header& h, const Vec3i& dims, const fs::path& path) {
    double b = h.quaternB, c = h.quaternC, d = h.quaternD;
    const Vec3d off = h.qoffset;
    if (!std::isfinite(b) || !std::isfinite(c) || !std::isfinite(d) || !std::isfinite(off.x) ||
        !std::isfinite(off.y) || !std::isfinite(off.z)) {
        return fail(ErrorCode::InvalidFormat, "qform quaternion or offset holds a non-finite value",
                    path);
    }
    // b, c, d are the vector part of a unit quaternion: their squares sum to at most 1. The
    // stored float32 values may exceed it by rounding only; more is not a rotation (a file
    // with b = c = d = 1 would otherwise come out as orientation "ARR").
    const double norm2 = b * b + c * c + d * d;
    if (norm2 > 1.0 + 1e-5) {
        return fail(ErrorCode::InvalidFormat,
                    "qform quatern_b, quatern_c, quatern_d = " + limits::number(b) + ", " +
                        limits::number(c) + ", " + limits::number(d) + ": their squares sum to " +
                        limits::number(norm2) + ", more than 1 (not a rotation)",
                    path);
    }
    double aa = 1.0 - norm2;
    double a = 0;
    if (aa < 1e-7) {
        // |(b,c,d)| is 1 (or a little more): a 180-degree rotation; renormalise (as nifti1_io).
        const double n = std::sqrt(b * b + c * c + d * d);
        if (!(n > 0))
            return fail(ErrorCode::InvalidFormat, "qform quaternion is degenerate", path);
        b /= n;
        c /= n;
        d /= n;
    } else {
        a = std::sqrt(aa);
    }
    const double qfac = h.pixdim[0] < 0 ? -1.0 : 1.0;
    Mat3 r;
    r.m[0] = {a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)};
    r.m[1] = {2 * (b * c + a * d), a * a + c * c - b * b - d * d, 2 * (c * d - a * b)};
    r.m[2] = {2 * (b * d - a * c), 2 * (c * d + a * b), a * a + d * d - c * c - b * b};
    RasAffine ras{};
    for (int axis = 0; axis < 3; ++axis) {
        LUCENT_ASSIGN_OR_RETURN(const double s, spacingFromPixdim(h, axis, path));
        const double scale = s * (axis == 2 ? qfac : 1.0);
        for (int row = 0; row < 3; ++row) ras[row][axis] = r.m[row][axis] * scale;
    }
    ras[0][3] = off.x;
    ras[1][3] = off.y;
    ras[2][3] = off.z;
    auto g = geometryFromRasAffine(ras, dims);
    if (!g)
        return fail(g.error().code, "qform: " + g.error().message, path);
    return g;
}

Result<VolumeGeometry> geometryOf(const Header& h, const Vec3i& dims, const fs::path& path) {
    if (h.sformCode > 0) {
        auto g = geometryFromRasAffine(h.srow, dims);
        if (!g)
            return fail(g.error().code, g.error().message, path);
        return g;
    }
    if (h.qformCode > 0)
        return geometryFromQform(h, dims, path);
    // Method 1 (ANALYZE compatibility): x = pixdim[1] * i, ... with the axes taken as RAS.
    RasAffine ras{};
    for (int axis = 0; axis < 3; ++axis) {
        LUCENT_ASSIGN_OR_RETURN(ras[axis][axis], spacingFromPixdim(h, axis, path));
    }
    auto g = geometryFromRasAffine(ras, dims);
    if (!g)
        return fail(g.error().code, g.error().message, path);
    return g;
}

// Physical values of the stored samples: raw * slope + inter, when scaling applies.
using Scaling = detail::SampleScaling;

// The shared sample type of a NIfTI datatype Lucent reads (sourceType refuses the others).
std::optional<detail::ElementType> elementTypeOf(int datatype) {
    using detail::ElementType;
    switch (datatype) {
        case kUInt8:
            return ElementType::UInt8;
        case kInt8:
            return ElementType::Int8;
        case kInt16:
            return ElementType::Int16;
        case kUInt16:
            return ElementType::UInt16;
        case kInt32:
            return ElementType::Int32;
        case kUInt32:
            return ElementType::UInt32;
        case kFloat32:
            return ElementType::Float32;
        case kFloat64:
            return ElementType::Float64;
        default:
            return std::nullopt;
    }
}

std::optional<VoxelType> nativeLucentType(int datatype) {
    switch (datatype) {
        case kUInt8:
            return VoxelType::UInt8;
        case kInt16:
            return VoxelType::Int16;
        case kUInt16:
            return VoxelType::UInt16;
        case kFloat32:
            return VoxelType::Float32;
        default:
            return std::nullopt;
    }
}

// Path of the data file of a .hdr/.img pair (the .img next to the header, optionally .gz).
fs::path pairedImagePath(const fs::path& headerPath) {
    std::string s = headerPath.string();
    auto endsWith = [&](const std::string& suffix) {
        return s.size() >= suffix.size() &&
               s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
    };
    if (endsWith(".hdr.gz"))
        return s.substr(0, s.size() - 7) + ".img.gz";
    if (endsWith(".hdr"))
        return s.substr(0, s.size() - 4) + ".img";
    fs::path p = headerPath;
    return p.replace_extension(".img");
}

struct Plan {
    Header header;
    Extent extent;
    SourceType source;
    VolumeGeometry geometry;
    Scaling scaling;
    std::uint64_t voxOffset = 0;
    std::uint64_t volumeBytes = 0;  // bytes of the first volume in the file's type
};

// qform_code and sform_code are NIFTI_XFORM_* codes 0..4 (NIfTI-2 adds 5, TEMPLATE_OTHER).
// Another code is kept as nifti1_io does (a positive code still selects its transform), with
// a warning that says which transform the geometry came from.
Result<void> checkXformCodes(const Header& h, const ReadOptions& options, const fs::path& path) {
    const char* used = h.sformCode > 0   ? "the sform"
                       : h.qformCode > 0 ? "the qform"
                                         : "pixdim only";
    for (const auto& [name, code] :
         {std::pair{"sform_code", h.sformCode}, std::pair{"qform_code", h.qformCode}}) {
        if (code < 0 || code > 5) {
            options.warning(path.string() + ": " + name + "=" + std::to_string(code) +
                            " is not a NIfTI transform code (0-5); the geometry comes from " +
                            used);
        }
    }
    return {};
}

// Everything that can be decided from the header alone, with every size checked.
Result<Plan> planRead(std::span<const std::byte> head,
                      const ReadOptions& options,
                      const fs::path& path) {
    Plan p;
    LUCENT_ASSIGN_OR_RETURN(p.header, parseHeader(head, path));
    const Header& h = p.header;
    LUCENT_ASSIGN_OR_RETURN(p.extent, extentOf(h, path));
    LUCENT_ASSIGN_OR_RETURN(p.source, sourceType(h.datatype, path));
    if (h.bitpix != p.source.bytes * 8) {
        return fail(ErrorCode::InvalidFormat,
                    "bitpix=" + std::to_string(h.bitpix) + " does not match datatype " +
                        std::to_string(h.datatype) + " (" + p.source.name + ", " +
                        std::to_string(p.source.bytes * 8) + " bits)",
                    path);
    }

    const double headerBytes = h.version == 1 ? kNifti1HeaderBytes : kNifti2HeaderBytes;
    if (!std::isfinite(h.voxOffset) || h.voxOffset < 0 || h.voxOffset != std::floor(h.voxOffset)) {
        return fail(ErrorCode::InvalidFormat,
                    "vox_offset=" + limits::number(h.voxOffset) +
                        " is not a whole, non-negative byte offset",
                    path);
    }
    if (!h.pair && h.voxOffset < headerBytes) {
        return fail(ErrorCode::InvalidFormat,
                    "vox_offset=" + limits::number(h.voxOffset) + " lies inside the " +
                        std::to_string(static_cast<int>(headerBytes)) + "-byte header",
                    path);
    }
    if (h.voxOffset > 0x1p52) {
        // NIfTI-2 stores it as int64: far beyond the end of any file.
        return fail(
            ErrorCode::InvalidFormat,
            "vox_offset=" + limits::number(h.voxOffset) + " lies beyond the end of the file", path);
    }
    p.voxOffset = static_cast<std::uint64_t>(h.voxOffset);

    // scl_slope = 0 means "no scaling" (nifti1.h); a non-finite slope is treated the same.
    if (h.sclSlope != 0 && std::isfinite(h.sclSlope)) {
        const double inter = std::isfinite(h.sclInter) ? h.sclInter : 0.0;
        p.scaling = {!(h.sclSlope == 1 && inter == 0), h.sclSlope, inter};
    }

    // Refuse absurd sizes before anything is allocated: the file's samples, and the output in
    // the widest type it can get (the file's own type when unscaled, else float32).
    auto sizeError = [&](Result<void> r) { return fail(r.error().code, r.error().message, path); };
    const auto native = nativeLucentType(h.datatype);
    const VoxelType widest = native && !p.scaling.active ? *native : VoxelType::Float32;
    if (auto r = checkVolumeSize(p.extent.dims, widest, options.maxBytes); !r)
        return sizeError(r);
    const auto voxels =
        static_cast<std::uint64_t>(p.extent.dims.x * p.extent.dims.y * p.extent.dims.z);
    p.volumeBytes = voxels * static_cast<std::uint64_t>(p.source.bytes);
    if (p.volumeBytes > options.maxBytes) {
        return fail(ErrorCode::TooLarge,
                    "volume of " + dimsText(p.extent.dims) + " " + p.source.name +
                        " voxels exceeds the " + std::to_string(options.maxBytes >> 20) +
                        " MiB memory limit (raise it with --max-memory)",
                    path);
    }

    LUCENT_ASSIGN_OR_RETURN(p.geometry, geometryOf(h, p.extent.dims, path));
    LUCENT_TRY(checkXformCodes(h, options, path));
    const char* from = h.sformCode > 0   ? "sform (srow_x/y/z)"
                       : h.qformCode > 0 ? "qform"
                                         : "pixdim";
    for (int a = 0; a < 3; ++a) {
        LUCENT_TRY(limits::checkSpacing(
            p.geometry.spacingMm[a],
            std::string("voxel size of axis ") + std::to_string(a) + " from the " + from, path));
        LUCENT_TRY(limits::checkPosition(
            p.geometry.originMm[a],
            std::string("origin of axis ") + std::to_string(a) + " from the " + from, path));
    }
    if (auto valid = p.geometry.validate(); !valid)
        return fail(valid.error().code, valid.error().message, path);
    return p;
}

// A sequential source of a file's bytes: a plain file, a gzip file inflated as it is read,
// or bytes already in memory. The voxels are
// read straight into the volume's buffer, so a load peaks at about the volume's size.
class ByteStream {
public:
    virtual ~ByteStream() = default;
    // A file (plain or gzip) whose voxels can be read whole, in place; nullptr for memory.
    virtual const class FileStream* file() const { return nullptr; }
    // Exactly out.size() bytes, or Truncated / InvalidFormat.
    virtual Result<void> read(std::span<std::byte> out) = 0;
    // Back to the first byte.
    virtual Result<void> rewind() = 0;
    // Bytes read since the first.
    std::uint64_t position() const { return position_; }

    // Reports position / total to `progress` every 4 MiB of the reads that follow (a 1 GiB
    // .nii.gz inflates for seconds); false from it cancels them.
    void reportTo(ProgressFn progress, std::uint64_t total) {
        progress_ = std::move(progress);
        progressTotal_ = std::max<std::uint64_t>(total, 1);
    }

    Result<void> readReporting(std::span<std::byte> out, const fs::path& path) {
        if (!progress_)
            return read(out);
        constexpr std::size_t kStep = std::size_t(1) << 22;
        for (std::size_t done = 0; done < out.size(); done += kStep) {
            LUCENT_TRY(read(out.subspan(done, std::min(kStep, out.size() - done))));
            if (!progress_(std::min(1.0, double(position_) / double(progressTotal_))))
                return fail(ErrorCode::Cancelled, "reading cancelled", path);
        }
        return {};
    }

    Result<void> skip(std::uint64_t n) {
        std::vector<std::byte> scratch(
            static_cast<std::size_t>(std::min<std::uint64_t>(n, 1 << 16)));
        while (n > 0) {
            const auto take = static_cast<std::size_t>(std::min<std::uint64_t>(n, scratch.size()));
            LUCENT_TRY(read(std::span<std::byte>(scratch).first(take)));
            n -= take;
        }
        return {};
    }

protected:
    std::uint64_t position_ = 0;

private:
    ProgressFn progress_;
    std::uint64_t progressTotal_ = 1;
};

class MemoryStream final : public ByteStream {
public:
    MemoryStream(std::span<const std::byte> data, fs::path path)
        : data_(data), path_(std::move(path)) {}
    Result<void> read(std::span<std::byte> out) override {
        if (data_.size() - position_ < out.size()) {
            return fail(ErrorCode::Truncated,
                        "voxel data ends at byte " + std::to_string(data_.size()) + ", but " +
                            std::to_string(position_ + out.size()) + " bytes are needed",
                        path_);
        }
        std::memcpy(out.data(), data_.data() + position_, out.size());
        position_ += out.size();
        return {};
    }
    Result<void> rewind() override {
        position_ = 0;
        return {};
    }

private:
    std::span<const std::byte> data_;
    fs::path path_;
};

bool fileIsGzip(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::array<std::byte, 2> magic{};
    in.read(reinterpret_cast<char*>(magic.data()), 2);
    return in.gcount() == 2 && isGzip(magic);
}

// A plain file, or a gzip file inflated as it is read (in 128 KiB chunks of the file).
class FileStream final : public ByteStream {
public:
    static Result<std::unique_ptr<FileStream>> open(const fs::path& path) {
        std::unique_ptr<FileStream> stream(new FileStream(path, fileIsGzip(path)));
        LUCENT_TRY(stream->rewind());
        return stream;
    }
    const FileStream* file() const override { return this; }
    const fs::path& path() const { return path_; }
    bool gzip() const { return gzip_; }
    Result<void> read(std::span<std::byte> out) override {
        std::size_t got = 0;
        if (inflater_) {
            LUCENT_ASSIGN_OR_RETURN(got, inflater_->read(out));
        } else {
            plain_.read(reinterpret_cast<char*>(out.data()),
                        static_cast<std::streamsize>(out.size()));
            got = static_cast<std::size_t>(plain_.gcount());
        }
        if (got < out.size()) {
            return fail(ErrorCode::Truncated,
                        "voxel data ends after " + std::to_string(position_ + got) +
                            " bytes (uncompressed), but " + std::to_string(position_ + out.size()) +
                            " are needed",
                        path_);
        }
        position_ += out.size();
        return {};
    }
    Result<void> rewind() override {
        position_ = 0;
        if (gzip_) {
            LUCENT_ASSIGN_OR_RETURN(auto in,
                                    Inflater::fromFile(path_, 0, DeflateWrapper::GzipOrZlib));
            inflater_ = std::make_unique<Inflater>(std::move(in));
            return {};
        }
        plain_.close();
        plain_.clear();
        plain_.open(path_, std::ios::binary);
        if (!plain_)
            return fail(ErrorCode::Io, "cannot open for reading", path_);
        return {};
    }

private:
    FileStream(fs::path path, bool gzip) : path_(std::move(path)), gzip_(gzip) {}
    fs::path path_;
    bool gzip_ = false;
    std::unique_ptr<Inflater> inflater_;
    std::ifstream plain_;
};

// Unscaled samples of a Lucent type from a file, straight into the voxel buffer (which is not
// zero-filled first): plain data by large parallel preads; gzip inflated whole into the
// buffer, the file's header landing in scratch bytes before the voxels. A gzip file whose
// vox_offset would misalign the voxels (NIfTI asks for a multiple of 16) streams instead.
bool readsInPlace(const FileStream& file, std::uint64_t dataOffset) {
    return !file.gzip() || (dataOffset % 16 == 0 && dataOffset <= (1u << 20));
}

Result<Volume> readNative(const Plan& p,
                          const FileStream& file,
                          std::uint64_t dataOffset,
                          VoxelType type,
                          const ReadOptions& options) {
    const fs::path& path = file.path();
    const std::size_t lead = file.gzip() ? static_cast<std::size_t>(dataOffset) : 0;
    LUCENT_ASSIGN_OR_RETURN(
        Volume volume,
        detail::withPath(Volume::createForOverwrite(p.geometry, type, options.maxBytes, lead),
                         path));
    if (file.gzip()) {
        // The compressed file is mapped, not copied; its size bounds nothing we allocate.
        LUCENT_ASSIGN_OR_RETURN(const FileBytes compressed,
                                FileBytes::open(path, std::numeric_limits<std::uint64_t>::max()));
        LUCENT_TRY(inflateInto(compressed.bytes(), volume.leadAndBytes(), path, options.progress));
    } else {
        LUCENT_TRY(
            readFileInto(path, dataOffset, volume.bytes(), options.progress, options.threads));
    }
    if (p.header.swapped)
        swapBytesInPlace(volume.bytes(), static_cast<std::size_t>(p.source.bytes));
    return volume;
}

// Conversions run over bounded chunks of the stream, never over a second whole copy.
constexpr std::size_t kChunkVoxels = std::size_t(1) << 20;

Result<Volume> decode(const Plan& p,
                      ByteStream& in,
                      std::uint64_t dataOffset,
                      const ReadOptions& options,
                      const fs::path& path) {
    in.reportTo(options.progress, dataOffset + p.volumeBytes);
    const auto native = nativeLucentType(p.header.datatype);
    Result<Volume> volume = makeError(ErrorCode::Internal, "not decoded", path);
    if (native && !p.scaling.active && in.file() && readsInPlace(*in.file(), dataOffset)) {
        LUCENT_ASSIGN_OR_RETURN(Volume direct,
                                readNative(p, *in.file(), dataOffset, *native, options));
        volume = std::move(direct);
    } else if (native && !p.scaling.active) {
        // Same type, no scaling: the bytes are the values (after a byte swap if needed).
        volume = Volume::createForOverwrite(p.geometry, *native, options.maxBytes);
        if (!volume)
            return fail(volume.error().code, volume.error().message, path);
        LUCENT_TRY(in.rewind());
        LUCENT_TRY(in.skip(dataOffset));
        auto out = volume->bytes();
        LUCENT_TRY(in.readReporting(out, path));
        if (p.header.swapped)
            swapBytesInPlace(out, static_cast<std::size_t>(p.source.bytes));
    } else {
        // The storage type depends on every physical value: the shared conversion reads the
        // samples from vox_offset twice, a chunk at a time.
        const auto n = static_cast<std::size_t>(p.geometry.voxelCount());
        const auto bytes = static_cast<std::size_t>(p.source.bytes);
        std::vector<std::byte> chunk(std::min(n, kChunkVoxels) * bytes);
        auto source = [&](const detail::SampleSink& sink) -> Result<void> {
            LUCENT_TRY(in.rewind());
            LUCENT_TRY(in.skip(dataOffset));
            for (std::size_t first = 0; first < n; first += kChunkVoxels) {
                const auto part =
                    std::span<std::byte>(chunk).first(std::min(kChunkVoxels, n - first) * bytes);
                LUCENT_TRY(in.readReporting(part, path));
                sink(part);
            }
            return {};
        };
        const bool bigEndian = hostIsLittleEndian() == p.header.swapped;
        LUCENT_ASSIGN_OR_RETURN(
            Volume converted,
            detail::volumeFromSampleSource(p.geometry, *elementTypeOf(p.header.datatype), bigEndian,
                                           1, options.maxBytes, path,
                                           {detail::TypeChoice::Physical, p.scaling}, source));
        volume = std::move(converted);
    }
    if (p.extent.volumes > 1) {
        const std::string count = p.extent.volumes == std::numeric_limits<std::uint64_t>::max()
                                      ? std::string("more than 10^19")
                                      : std::to_string(p.extent.volumes);
        options.warning(path.string() + ": holds " + count + " volumes; only the first is read");
        volume->info().notes.push_back("first of " + count + " volumes in the file");
    }
    volume->info().sourceFormat = "nifti";
    volume->info().modality = "";
    return volume;
}

// Refuses, before anything is allocated, a file too small to hold the first volume: plain
// data must be at least as long, and deflate expands at most 1032:1.
Result<void> checkFileHolds(const Plan& p,
                            std::uint64_t dataOffset,
                            std::uint64_t fileSize,
                            bool gzip,
                            const fs::path& path) {
    const std::uint64_t need = dataOffset + p.volumeBytes;
    if (gzip) {
        constexpr std::uint64_t kMaxRatio = 1032;
        if (fileSize < (need - std::min<std::uint64_t>(need, 1 << 16)) / kMaxRatio) {
            return fail(ErrorCode::Truncated,
                        std::to_string(fileSize) + " bytes of gzip data cannot hold the " +
                            std::to_string(need) + " bytes that " + dimsText(p.extent.dims) + " " +
                            p.source.name + " voxels from vox_offset " +
                            std::to_string(dataOffset) + " need",
                        path);
        }
        return {};
    }
    if (dataOffset > fileSize) {
        return fail(ErrorCode::InvalidFormat,
                    "vox_offset=" + std::to_string(dataOffset) +
                        " lies beyond the end of the file (" + std::to_string(fileSize) + " bytes)",
                    path);
    }
    if (fileSize < need) {
        return fail(ErrorCode::Truncated,
                    "voxel data ends at byte " + std::to_string(fileSize) + ", but " +
                        dimsText(p.extent.dims) + " " + p.source.name + " voxels from vox_offset " +
                        std::to_string(dataOffset) + " need " + std::to_string(need) + " bytes",
                    path);
    }
    return {};
}

std::uint64_t fileSizeOf(const fs::path& path) {
    std::error_code ec;
    const auto size = fs::file_size(path, ec);
    return ec ? 0 : static_cast<std::uint64_t>(size);
}

// A .hdr/.img pair: the voxels are at vox_offset in the image file (plain or gzip).
Result<Volume> readPairData(const Plan& p, const ReadOptions& options, const fs::path& headerPath) {
    const fs::path imagePath = pairedImagePath(headerPath);
    std::error_code ec;
    if (!fs::is_regular_file(imagePath, ec)) {
        return fail(ErrorCode::NotFound,
                    "header has magic \"ni" + std::to_string(p.header.version) +
                        "\" but its image file " + imagePath.filename().string() +
                        " does not exist",
                    headerPath);
    }
    LUCENT_TRY(
        checkFileHolds(p, p.voxOffset, fileSizeOf(imagePath), fileIsGzip(imagePath), imagePath));
    LUCENT_ASSIGN_OR_RETURN(const auto stream, FileStream::open(imagePath));
    return decode(p, *stream, p.voxOffset, options, imagePath);
}

}  // namespace

bool looksLikeNifti(std::span<const std::byte> head) {
    if (head.size() < static_cast<std::size_t>(kNifti1HeaderBytes))
        return false;
    const char* c = reinterpret_cast<const char*>(head.data());
    for (bool swapped : {false, true}) {
        const std::int32_t size = rawInt32(head, swapped);
        if (size == kNifti1HeaderBytes) {
            const char* m = c + n1::kMagic;
            if (m[0] == 'n' && (m[1] == '+' || m[1] == 'i') && m[2] == '1' && m[3] == '\0')
                return true;
        }
        if (size == kNifti2HeaderBytes) {
            const char* m = c + n2::kMagic;
            if (m[0] == 'n' && (m[1] == '+' || m[1] == 'i') && m[2] == '2' && m[3] == '\0')
                return true;
        }
    }
    return false;
}

Result<Volume> readNiftiBytes(std::span<const std::byte> data,
                              const ReadOptions& options,
                              const fs::path& path) {
    std::vector<std::byte> inflated;
    std::span<const std::byte> bytes = data;
    if (isGzip(data)) {
        // Header first, then only as much of the stream as the first volume needs.
        LUCENT_ASSIGN_OR_RETURN(const auto head, inflatePrefix(data, kNifti2HeaderBytes, path));
        LUCENT_ASSIGN_OR_RETURN(const Plan headPlan, planRead(head, options, path));
        const std::uint64_t need =
            headPlan.header.pair ? kNifti2HeaderBytes : headPlan.voxOffset + headPlan.volumeBytes;
        LUCENT_ASSIGN_OR_RETURN(inflated, inflatePrefix(data, need, path, options.progress));
        bytes = inflated;
    }
    LUCENT_ASSIGN_OR_RETURN(const Plan plan, planRead(bytes, options, path));
    if (plan.header.pair)
        return readPairData(plan, options, path);
    LUCENT_TRY(checkFileHolds(plan, plan.voxOffset, bytes.size(), false, path));
    MemoryStream stream(bytes, path);
    return decode(plan, stream, plan.voxOffset, options, path);
}

Result<Volume> readNifti(const fs::path& path, const ReadOptions& options) {
    std::error_code ec;
    if (!fs::exists(path, ec))
        return fail(ErrorCode::NotFound, "file does not exist", path);
    if (fs::is_directory(path, ec))
        return fail(ErrorCode::InvalidFormat, "is a directory, expected a file", path);
    const std::uint64_t fileSize = fs::file_size(path, ec);
    if (ec)
        return fail(ErrorCode::Io, "cannot read file size: " + ec.message(), path);
    if (!fs::is_regular_file(path, ec))
        return fail(ErrorCode::InvalidFormat, "is not a regular file", path);
    LUCENT_ASSIGN_OR_RETURN(const auto stream, FileStream::open(path));
    // The header (of either version), then the first volume straight into the voxel buffer.
    std::vector<std::byte> head(kNifti2HeaderBytes);
    auto headRead = stream->read(head);
    if (!headRead) {
        // Shorter than a NIfTI-2 header: parse what there is (a NIfTI-1 header is 348 bytes).
        LUCENT_TRY(stream->rewind());
        head.clear();
        std::array<std::byte, 1> b{};
        while (head.size() < kNifti2HeaderBytes && stream->read(b)) head.push_back(b[0]);
    }
    LUCENT_ASSIGN_OR_RETURN(const Plan plan, planRead(head, options, path));
    if (plan.header.pair)
        return readPairData(plan, options, path);
    LUCENT_TRY(checkFileHolds(plan, plan.voxOffset, fileSize, fileIsGzip(path), path));
    return decode(plan, *stream, plan.voxOffset, options, path);
}

}  // namespace lucent::io
