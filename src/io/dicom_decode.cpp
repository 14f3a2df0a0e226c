// DICOM pixel decoding through GDCM (every transfer syntax it decodes) and the mapping of
// stored values to physical ones: BitsStored masking and sign extension,
// RescaleSlope/Intercept, colour to luminance. MONOCHROME1 does not change values: it only
// says how to display them (PS3.3 C.7.6.3.1.2), so the caller records it as a display flag.
#include <gdcmImage.h>
#include <gdcmImageReader.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <vector>

#include "io/dicom_internal.h"

namespace lucent::io::dicom {

namespace {

struct StoredRange {
    double lo = 0;
    double hi = 0;
};

StoredRange storedRange(int bitsStored, bool isSigned) {
    const double span = std::ldexp(1.0, bitsStored);
    if (isSigned)
        return {-span / 2, span / 2 - 1};
    return {0, span - 1};
}

bool isColour(const std::string& pi) {
    return pi == "RGB" || pi.rfind("YBR", 0) == 0;
}

bool isIntegral(double v) {
    return std::isfinite(v) && v == std::floor(v);
}

}  // namespace

Result<PixelPlan> planPixels(const std::vector<const FileHeader*>& files, const std::string& name) {
    PixelPlan plan;
    if (files.empty())
        return makeError(ErrorCode::InvalidFormat, "no image files", name);
    const FileHeader& first = *files.front();
    if (first.bitsAllocated != 8 && first.bitsAllocated != 16 && first.bitsAllocated != 32) {
        return makeError(ErrorCode::Unsupported,
                         "BitsAllocated " + std::to_string(first.bitsAllocated) +
                             " (only 8, 16 and 32 are supported)",
                         name);
    }
    // GDCM takes any "PALETTE..." value for PALETTE COLOR and asserts when the LUTs are missing.
    if (first.photometric.rfind("PALETTE", 0) == 0) {
        return makeError(ErrorCode::Unsupported, "PALETTE COLOR images are not supported", name);
    }
    if (first.samplesPerPixel == 3 && isColour(first.photometric)) {
        plan.luminance = true;
        plan.type = first.bitsAllocated == 8 ? VoxelType::UInt8 : VoxelType::Float32;
        return plan;
    }
    if (first.samplesPerPixel != 1) {
        return makeError(ErrorCode::Unsupported,
                         "SamplesPerPixel " + std::to_string(first.samplesPerPixel) + " with " +
                             first.photometric + " is not supported",
                         name);
    }
    bool noRescale = true;
    bool integral = true;
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (const FileHeader* f : files) {
        if (!std::isfinite(f->slope) || !std::isfinite(f->intercept) || f->slope == 0) {
            return makeError(ErrorCode::InvalidFormat,
                             "RescaleSlope/Intercept must be finite with slope != 0", f->name());
        }
        if (f->bitsStored < 1 || f->bitsStored > f->bitsAllocated) {
            return makeError(ErrorCode::InvalidFormat,
                             "BitsStored " + std::to_string(f->bitsStored) +
                                 " with BitsAllocated " + std::to_string(f->bitsAllocated),
                             f->name());
        }
        noRescale = noRescale && f->slope == 1 && f->intercept == 0;
        integral = integral && isIntegral(f->slope) && isIntegral(f->intercept);
        const StoredRange r = storedRange(f->bitsStored, f->pixelRepresentation == 1);
        const double a = r.lo * f->slope + f->intercept;
        const double b = r.hi * f->slope + f->intercept;
        lo = std::min({lo, a, b});
        hi = std::max({hi, a, b});
    }
    if (noRescale && first.pixelRepresentation == 0 && first.bitsAllocated == 8) {
        plan.type = VoxelType::UInt8;
    } else if (noRescale && first.pixelRepresentation == 0 && hi <= 65535) {
        plan.type = VoxelType::UInt16;
    } else if (integral && lo >= -32768 && hi <= 32767) {
        plan.type = VoxelType::Int16;
    } else if (integral && lo >= 0 && hi <= 65535) {
        plan.type = VoxelType::UInt16;
    } else {
        plan.type = VoxelType::Float32;
        plan.mayNarrowToInt16 = integral;
    }
    return plan;
}

namespace {

// How to turn one decoded frame's samples into physical values.
struct FrameLayout {
    std::int64_t pixels = 0;
    int samples = 1;
    int bytesPerSample = 2;
    bool isSigned = false;
    int bitsStored = 16;
    int highBit = 15;
    bool planar = false;
    std::string photometric;
    double slope = 1;
    double intercept = 0;
};

template <class S>
std::int64_t loadSample(const char* p) {
    S v;
    std::memcpy(&v, p, sizeof(S));
    return std::int64_t(v);
}

// Stored value -> masked, sign-extended integer (PS3.5 8.1.1: bits above HighBit are not
// pixel data).
inline std::int64_t maskStored(std::uint64_t raw, const FrameLayout& l) {
    const int shift = std::max(0, l.highBit + 1 - l.bitsStored);
    const std::uint64_t mask = l.bitsStored >= 64 ? ~0ull : ((1ull << l.bitsStored) - 1);
    const std::uint64_t u = (raw >> shift) & mask;
    if (l.isSigned && (u >> (l.bitsStored - 1)) & 1u)
        return std::int64_t(u) - (std::int64_t(1) << l.bitsStored);
    return std::int64_t(u);
}

template <class T>
inline T toStorage(double v) {
    if constexpr (std::is_same_v<T, float>) {
        return float(v);
    } else {
        const double lo = double(std::numeric_limits<T>::min());
        const double hi = double(std::numeric_limits<T>::max());
        return T(std::clamp(std::nearbyint(v), lo, hi));
    }
}

// The physical value of one stored sample (masked, rescaled). The modality rescale applies to
// the stored value as it is for MONOCHROME1 too (PS3.3 C.11.1): the minimum-is-white meaning
// belongs to the display after the VOI transform, not to the values.
template <class T>
T physicalValue(std::uint64_t raw, const FrameLayout& l) {
    return toStorage<T>(double(maskStored(raw, l)) * l.slope + l.intercept);
}

// 8- and 16-bit samples go through a table of every possible stored value: the same
// function as the per-pixel path, evaluated 2^16 times instead of once per voxel.
// swapBytes: the samples are big endian (Explicit VR Big Endian read without GDCM).
template <class T, class S>
void convertMono(const char* src, T* dst, const FrameLayout& l, bool swapBytes = false) {
    if constexpr (sizeof(S) <= 2) {
        // Every file of a series shares one layout, so each thread keeps its last table.
        constexpr std::size_t kValues = std::size_t(1) << (8 * sizeof(S));
        thread_local std::vector<T> table;
        thread_local std::array<double, 5> tableKey{};
        const std::array<double, 5> key{double(l.bitsStored), double(l.highBit), double(l.isSigned),
                                        l.slope, l.intercept};
        if (table.size() != kValues || key != tableKey) {
            table.resize(kValues);
            for (std::size_t raw = 0; raw < kValues; ++raw) table[raw] = physicalValue<T>(raw, l);
            tableKey = key;
        }
        const auto* samples = reinterpret_cast<const unsigned char*>(src);
        for (std::int64_t p = 0; p < l.pixels; ++p) {
            S raw;
            std::memcpy(&raw, samples + p * std::int64_t(sizeof(S)), sizeof(S));
            if constexpr (sizeof(S) == 2) {
                if (swapBytes)
                    raw = S((raw >> 8) | (raw << 8));
            }
            dst[p] = table[raw];
        }
    } else {
        for (std::int64_t p = 0; p < l.pixels; ++p) {
            const auto raw =
                std::uint64_t(loadSample<S>(src + p * std::int64_t(sizeof(S)))) & 0xffffffffull;
            dst[p] = physicalValue<T>(raw, l);
        }
    }
}

template <class T, class S>
void convertColour(const char* src, T* dst, const FrameLayout& l, std::int64_t frameBytes) {
    const std::int64_t n = l.pixels;
    const bool ybr = l.photometric.rfind("YBR", 0) == 0;
    const bool subsampled = frameBytes < n * 3 * std::int64_t(sizeof(S));  // YBR_FULL_422 raw
    for (std::int64_t p = 0; p < n; ++p) {
        double y = 0;
        if (subsampled) {
            // YBR_FULL_422: Y0 Y1 Cb Cr for each pair of pixels (PS3.3 C.7.6.3.1.2).
            y = double(loadSample<S>(src + ((p / 2) * 4 + p % 2) * std::int64_t(sizeof(S))));
        } else {
            auto sample = [&](int c) {
                const std::int64_t idx = l.planar ? c * n + p : p * 3 + c;
                return double(loadSample<S>(src + idx * std::int64_t(sizeof(S))));
            };
            // ITU-R BT.601 luma; a YBR image already carries it in its first sample.
            y = ybr ? sample(0) : 0.299 * sample(0) + 0.587 * sample(1) + 0.114 * sample(2);
        }
        dst[p] = toStorage<T>(y);
    }
}

template <class T>
void convertFrame(const char* src, void* dstVoid, const FrameLayout& l, std::int64_t frameBytes) {
    T* dst = static_cast<T*>(dstVoid);
    if (l.samples == 3) {
        if (l.bytesPerSample == 1)
            convertColour<T, std::uint8_t>(src, dst, l, frameBytes);
        else if (l.bytesPerSample == 2)
            convertColour<T, std::uint16_t>(src, dst, l, frameBytes);
        else
            convertColour<T, std::uint32_t>(src, dst, l, frameBytes);
        return;
    }
    switch (l.bytesPerSample) {
        case 1:
            convertMono<T, std::uint8_t>(src, dst, l);
            break;
        case 2:
            convertMono<T, std::uint16_t>(src, dst, l);
            break;
        default:
            convertMono<T, std::uint32_t>(src, dst, l);
            break;
    }
}

bool isNativeSyntax(const std::string& ts) {
    return ts == "1.2.840.10008.1.2" || ts == "1.2.840.10008.1.2.1" || ts == "1.2.840.10008.1.2.2";
}

// Compressed transfer syntaxes GDCM 3.0 decodes (PS3.5 A.4): deflate, RLE, JPEG (baseline,
// extended, progressive, lossless), JPEG-LS, JPEG 2000. Any other UID (MPEG, HTJ2K, JPIP,
// Deflated Image Frame, private or misspelt ones) is a feature Lucent lacks, not damage.
bool gdcmDecodes(const std::string& ts) {
    static const char* const kDecoded[] = {
        "1.2.840.10008.1.2.1.99", "1.2.840.10008.1.2.5",    "1.2.840.10008.1.2.4.50",
        "1.2.840.10008.1.2.4.51", "1.2.840.10008.1.2.4.52", "1.2.840.10008.1.2.4.53",
        "1.2.840.10008.1.2.4.55", "1.2.840.10008.1.2.4.57", "1.2.840.10008.1.2.4.70",
        "1.2.840.10008.1.2.4.80", "1.2.840.10008.1.2.4.81", "1.2.840.10008.1.2.4.90",
        "1.2.840.10008.1.2.4.91", "1.2.840.10008.1.2.4.92", "1.2.840.10008.1.2.4.93"};
    for (const char* known : kDecoded) {
        if (ts == known)
            return true;
    }
    return false;
}

template <class T>
void convertNativeFrame(const char* src, void* dst, const FrameLayout& l, bool bigEndian) {
    if (l.bytesPerSample == 1) {
        convertMono<T, std::uint8_t>(src, static_cast<T*>(dst), l);
    } else {
        convertMono<T, std::uint16_t>(src, static_cast<T*>(dst), l, bigEndian);
    }
}

// BitsStored / HighBit that BitsAllocated cannot hold: the whole sample is the value.
void clampStoredBits(FrameLayout& l) {
    if (l.bitsStored < 1 || l.bitsStored > 8 * l.bytesPerSample)
        l.bitsStored = 8 * l.bytesPerSample;
    if (l.highBit < l.bitsStored - 1 || l.highBit >= 8 * l.bytesPerSample)
        l.highBit = l.bitsStored - 1;
}

// A native (uncompressed) PixelData shorter than the header promises is a truncated file.
Result<void> checkNativeLength(const FileHeader& h, std::uint64_t frameBytes) {
    const std::uint64_t need = frameBytes * std::uint64_t(h.frames);
    if (h.pixelDataOffset + need > h.fileSize) {
        return makeError(ErrorCode::Truncated,
                         "PixelData holds " + std::to_string(h.fileSize - h.pixelDataOffset) +
                             " bytes, the header promises " + std::to_string(need),
                         h.name(), std::int64_t(h.pixelDataOffset));
    }
    return {};
}

// Uncompressed grey images (Implicit/Explicit VR Little Endian, Explicit Big Endian) are read
// straight from the PixelData bytes into a per-thread buffer and converted through the value
// table. gdcm::ImageReader would parse the file again and copy the pixels through two fresh
// buffers, which measured as most of the load time of a 512x512x140 CT series. Returns
// nullopt when the file needs GDCM (compressed, colour, unusual bit depths).
std::optional<Result<void>> decodeNative(const FileHeader& h,
                                         const PixelPlan& plan,
                                         const std::vector<FrameTarget>& targets) {
    const bool bigEndian = h.transferSyntax == "1.2.840.10008.1.2.2";
    const bool gray = h.photometric == "MONOCHROME1" || h.photometric == "MONOCHROME2";
    if (!isNativeSyntax(h.transferSyntax) || !h.hasPixelData || h.pixelDataOffset == 0 || !gray ||
        h.samplesPerPixel != 1 || plan.luminance ||
        (h.bitsAllocated != 8 && h.bitsAllocated != 16)) {
        return std::nullopt;
    }
    FrameLayout l;
    l.pixels = std::int64_t(h.rows) * h.columns;
    l.bytesPerSample = h.bitsAllocated / 8;
    l.isSigned = h.pixelRepresentation == 1;
    l.bitsStored = h.bitsStored;
    l.highBit = h.highBit;
    l.slope = h.slope;
    l.intercept = h.intercept;
    clampStoredBits(l);
    const std::uint64_t frameBytes = std::uint64_t(l.pixels) * std::uint64_t(l.bytesPerSample);
    if (auto length = checkNativeLength(h, frameBytes); !length)
        return length;
    thread_local std::vector<char> buffer;
    for (const FrameTarget& t : targets) {
        if (t.frame < 0 || t.frame >= h.frames) {
            return Result<void>(
                makeError(ErrorCode::Internal, "frame index out of range", h.name()));
        }
        const std::uint64_t offset = h.pixelDataOffset + std::uint64_t(t.frame) * frameBytes;
        const char* src = nullptr;
        if (h.source.memory) {
            src = h.source.memory->data() + offset;
        } else {
            buffer.resize(frameBytes);
            std::ifstream in(h.source.path, std::ios::binary);
            in.seekg(std::streamoff(offset));
            in.read(buffer.data(), std::streamsize(frameBytes));
            if (std::uint64_t(in.gcount()) != frameBytes) {
                return Result<void>(
                    makeError(ErrorCode::Io, "cannot read the pixel data", h.name()));
            }
            src = buffer.data();
        }
        switch (plan.type) {
            case VoxelType::UInt8:
                convertNativeFrame<std::uint8_t>(src, t.dst, l, bigEndian);
                break;
            case VoxelType::Int16:
                convertNativeFrame<std::int16_t>(src, t.dst, l, bigEndian);
                break;
            case VoxelType::UInt16:
                convertNativeFrame<std::uint16_t>(src, t.dst, l, bigEndian);
                break;
            case VoxelType::Float32:
                convertNativeFrame<float>(src, t.dst, l, bigEndian);
                break;
        }
    }
    return Result<void>();
}

Result<void> decodeImpl(const FileHeader& h,
                        const PixelPlan& plan,
                        const std::vector<FrameTarget>& targets,
                        std::uint64_t maxBytes) {
    const std::string& name = h.name();
    // Refuse absurd declared sizes before GDCM allocates anything for them.
    const double declared = double(h.rows) * double(h.columns) * double(h.frames) *
                            double(std::max(1, h.samplesPerPixel)) *
                            double(std::max(1, (h.bitsAllocated + 7) / 8));
    if (declared > double(maxBytes)) {
        return makeError(ErrorCode::TooLarge,
                         "pixel data of " + std::to_string(h.columns) + "x" +
                             std::to_string(h.rows) + "x" + std::to_string(h.frames) +
                             " frames exceeds the memory limit",
                         name);
    }
    if (auto native = decodeNative(h, plan, targets))
        return std::move(*native);
    if (!isNativeSyntax(h.transferSyntax) && !gdcmDecodes(h.transferSyntax)) {
        return makeError(
            ErrorCode::Unsupported,
            "transfer syntax " +
                (h.transferSyntax.empty() ? std::string("(unknown)") : h.transferSyntax) +
                " is not supported",
            name);
    }
    gdcm::ImageReader reader;
    const auto stream = attachSource(reader, h.source);
    if (!reader.Read()) {
        // Video (MPEG-2/4, HEVC: 1.2.840.10008.1.2.4.10x) and JPIP (.94, .95) have no decoder here.
        const std::string& ts = h.transferSyntax;
        const std::string jpeg = "1.2.840.10008.1.2.4.";
        if (ts.rfind(jpeg, 0) == 0 &&
            (ts.substr(jpeg.size()).rfind("10", 0) == 0 || ts.substr(jpeg.size()) == "94" ||
             ts.substr(jpeg.size()) == "95")) {
            return makeError(ErrorCode::Unsupported,
                             "transfer syntax " + ts + " (video or JPIP) is not supported", name);
        }
        return makeError(ErrorCode::InvalidFormat,
                         "GDCM cannot read the image (transfer syntax " + h.transferSyntax + ")",
                         name);
    }
    const gdcm::Image& image = reader.GetImage();
    const unsigned nDims = image.GetNumberOfDimensions();
    const std::int64_t columns = image.GetDimension(0);
    const std::int64_t rows = image.GetDimension(1);
    const std::int64_t frames = nDims >= 3 ? image.GetDimension(2) : 1;
    if (columns != h.columns || rows != h.rows || frames < h.frames) {
        return makeError(ErrorCode::InvalidFormat, "image dimensions disagree with the header",
                         name);
    }
    const gdcm::PixelFormat& pf = image.GetPixelFormat();
    FrameLayout l;
    l.pixels = rows * columns;
    l.samples = pf.GetSamplesPerPixel();
    l.bytesPerSample = pf.GetBitsAllocated() / 8;
    l.isSigned = pf.GetPixelRepresentation() == 1;
    l.bitsStored = pf.GetBitsStored();
    l.highBit = pf.GetHighBit();
    l.planar = image.GetPlanarConfiguration() == 1;
    l.slope = h.slope;
    l.intercept = h.intercept;
    if (l.bytesPerSample != 1 && l.bytesPerSample != 2 && l.bytesPerSample != 4) {
        return makeError(ErrorCode::Unsupported,
                         "decoded BitsAllocated " + std::to_string(pf.GetBitsAllocated()), name);
    }
    clampStoredBits(l);
    if ((l.samples == 3) != plan.luminance || (l.samples != 1 && l.samples != 3)) {
        return makeError(ErrorCode::Unsupported,
                         "unexpected SamplesPerPixel " + std::to_string(l.samples), name);
    }
    const std::uint64_t length = image.GetBufferLength();
    if (length > maxBytes) {
        return makeError(ErrorCode::TooLarge, "decoded pixel data exceeds the memory limit", name);
    }
    const std::int64_t fullFrameBytes = l.pixels * l.samples * l.bytesPerSample;
    const std::int64_t frameBytes = plan.luminance ? std::int64_t(length) / frames : fullFrameBytes;
    if (frameBytes <= 0 || std::int64_t(length) < frameBytes * frames) {
        return makeError(ErrorCode::InvalidFormat, "decoded pixel buffer is shorter than the image",
                         name);
    }
    if (isNativeSyntax(h.transferSyntax) && h.pixelDataOffset > 0) {
        const std::int64_t perFrame =
            h.photometric == "YBR_FULL_422" ? l.pixels * 2 * l.bytesPerSample : fullFrameBytes;
        LUCENT_TRY(checkNativeLength(h, std::uint64_t(perFrame)));
    }
    std::vector<char> buffer(length);
    if (!image.GetBuffer(buffer.data())) {
        return makeError(ErrorCode::InvalidFormat,
                         "cannot decode the pixel data (transfer syntax " + h.transferSyntax +
                             "; truncated or corrupt)",
                         name);
    }
    // Codecs may report the colour space they decoded to (e.g. YBR_FULL_422 JPEG -> RGB).
    const char* pi =
        gdcm::PhotometricInterpretation::GetPIString(image.GetPhotometricInterpretation());
    l.photometric = pi ? pi : h.photometric;
    for (const FrameTarget& t : targets) {
        if (t.frame < 0 || t.frame >= frames) {
            return makeError(ErrorCode::Internal, "frame index out of range", name);
        }
        const char* src = buffer.data() + t.frame * frameBytes;
        switch (plan.type) {
            case VoxelType::UInt8:
                convertFrame<std::uint8_t>(src, t.dst, l, frameBytes);
                break;
            case VoxelType::Int16:
                convertFrame<std::int16_t>(src, t.dst, l, frameBytes);
                break;
            case VoxelType::UInt16:
                convertFrame<std::uint16_t>(src, t.dst, l, frameBytes);
                break;
            case VoxelType::Float32:
                convertFrame<float>(src, t.dst, l, frameBytes);
                break;
        }
    }
    return {};
}

}  // namespace

Result<void> decodeFrames(const FileHeader& header,
                          const PixelPlan& plan,
                          const std::vector<FrameTarget>& targets,
                          std::uint64_t maxBytes) {
    quietGdcm();
    try {
        return decodeImpl(header, plan, targets, maxBytes);
    } catch (const std::bad_alloc&) {
        throw;
    } catch (const std::exception& e) {
        return makeError(ErrorCode::InvalidFormat, std::string("cannot decode: ") + e.what(),
                         header.name());
    } catch (...) {
        return makeError(ErrorCode::InvalidFormat, "cannot decode the pixel data", header.name());
    }
}

}  // namespace lucent::io::dicom
