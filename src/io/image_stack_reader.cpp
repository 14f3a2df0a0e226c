// Image stacks: a directory (or glob) of PNG/JPEG/BMP/TIFF slices, in natural file-name
// order, stacked into one uint8 or uint16 volume. The files carry no geometry, so spacing and
// orientation come from ReadOptions; the origin is (0,0,0) at voxel (0,0,0) because nothing in
// the files says where the patient was.
#include <lucent/core/parallel.h>
#include <lucent/io/file_util.h>
#include <lucent/io/image_stack.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <mutex>

#include "io/image_decode.h"

namespace lucent::io {

namespace fs = std::filesystem;

namespace detail {

SliceFormat sliceFormatOf(std::span<const std::byte> head) {
    auto at = [&](std::size_t i) {
        return i < head.size() ? std::to_integer<unsigned>(head[i]) : 0x100u;
    };
    if (at(0) == 0x89 && at(1) == 'P' && at(2) == 'N' && at(3) == 'G')
        return SliceFormat::Png;
    if (at(0) == 0xFF && at(1) == 0xD8 && at(2) == 0xFF)
        return SliceFormat::Jpeg;
    if ((at(0) == 'I' && at(1) == 'I' && (at(2) == 42 || at(2) == 43) && at(3) == 0) ||
        (at(0) == 'M' && at(1) == 'M' && at(2) == 0 && (at(3) == 42 || at(3) == 43))) {
        return SliceFormat::Tiff;  // classic TIFF (42) or BigTIFF (43)
    }
    if (at(0) == 'B' && at(1) == 'M') {
        // "BM" alone is a weak signature (a text file may start with it): also require a
        // known info-header size at byte 14 (BITMAPCOREHEADER ... BITMAPV5HEADER).
        const unsigned infoBytes = at(14) | at(15) << 8 | at(16) << 16 | at(17) << 24;
        for (unsigned known : {12u, 40u, 52u, 56u, 64u, 108u, 124u}) {
            if (infoBytes == known)
                return SliceFormat::Bmp;
        }
    }
    return SliceFormat::Unknown;
}

const char* toString(SliceFormat format) {
    switch (format) {
        case SliceFormat::Png:
            return "PNG";
        case SliceFormat::Jpeg:
            return "JPEG";
        case SliceFormat::Bmp:
            return "BMP";
        case SliceFormat::Tiff:
            return "TIFF";
        case SliceFormat::Unknown:
            break;
    }
    return "unknown";
}

Result<void> checkImageSize(std::int64_t width,
                            std::int64_t height,
                            int channels,
                            int bytesPerSample,
                            std::uint64_t maxBytes,
                            const Name& name,
                            const char* format) {
    const std::string size = std::to_string(width) + "x" + std::to_string(height);
    if (width <= 0 || height <= 0) {
        return makeError(ErrorCode::InvalidFormat,
                         std::string(format) + " image size " + size + " is invalid", name);
    }
    // Each factor is below 2^32 (width, height) or tiny, so do the product in long double to
    // see overflow without wrapping.
    const long double bytes = static_cast<long double>(width) * static_cast<long double>(height) *
                              static_cast<long double>(channels) *
                              static_cast<long double>(bytesPerSample);
    if (bytes > static_cast<long double>(maxBytes)) {
        return makeError(ErrorCode::TooLarge,
                         std::string(format) + " image of " + size + " pixels needs " +
                             std::to_string(static_cast<unsigned long long>(bytes / (1 << 20))) +
                             " MiB, above the memory limit of " + std::to_string(maxBytes >> 20) +
                             " MiB (raise it with --max-memory)",
                         name);
    }
    return {};
}

Result<SliceHeader> decodeSlice(std::span<const std::byte> data,
                                const Name& name,
                                std::uint64_t maxBytes,
                                const SliceDestination& destination) {
    switch (sliceFormatOf(data)) {
        case SliceFormat::Png:
            return decodePng(data, name, maxBytes, destination);
        case SliceFormat::Jpeg:
            return decodeJpeg(data, name, maxBytes, destination);
        case SliceFormat::Bmp:
            return decodeBmp(data, name, maxBytes, destination);
        case SliceFormat::Tiff:
            return decodeTiff(data, name, maxBytes, destination);
        case SliceFormat::Unknown:
            break;
    }
    if (data.empty())
        return makeError(ErrorCode::Truncated, "empty file, expected a PNG/JPEG/BMP/TIFF image",
                         name);
    return makeError(ErrorCode::InvalidFormat,
                     "not a PNG, JPEG, BMP or TIFF image (unknown magic number)", name);
}

}  // namespace detail

Result<SliceImage> decodeSliceImage(std::span<const std::byte> data,
                                    const fs::path& nameForMessages,
                                    std::uint64_t maxBytes) {
    SliceImage image;
    LUCENT_TRY(
        detail::decodeSlice(data, nameForMessages, maxBytes,
                            [&](const detail::SliceHeader& h) -> Result<std::span<std::byte>> {
                                image.width = h.width;
                                image.height = h.height;
                                image.bitsPerSample = h.bitsPerSample;
                                image.pixels.assign(h.outputBytes(), std::byte{0});
                                return std::span<std::byte>(image.pixels);
                            }));
    return image;
}

bool isSliceImageFile(const fs::path& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        return false;
    std::ifstream in(path, std::ios::binary);
    std::byte head[18] = {};
    in.read(reinterpret_cast<char*>(head), sizeof head);
    const auto got = static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0));
    return detail::sliceFormatOf({head, got}) != detail::SliceFormat::Unknown;
}

// Splits names into digit runs and other runs. Digit runs compare by numeric value (without
// converting, so any length works); equal values tie-break by run length ("1" < "01"), and
// names equal under all that fall back to plain text order, which keeps the order strict.
bool naturalLess(const std::string& a, const std::string& b) {
    auto isDigit = [](char c) { return c >= '0' && c <= '9'; };
    std::size_t i = 0, j = 0;
    int lengthTie = 0;  // first digit-run length difference seen, as a tie-breaker
    while (i < a.size() && j < b.size()) {
        if (isDigit(a[i]) && isDigit(b[j])) {
            std::size_t iEnd = i, jEnd = j;
            while (iEnd < a.size() && isDigit(a[iEnd])) ++iEnd;
            while (jEnd < b.size() && isDigit(b[jEnd])) ++jEnd;
            std::size_t iSig = i, jSig = j;  // skip leading zeros
            while (iSig + 1 < iEnd && a[iSig] == '0') ++iSig;
            while (jSig + 1 < jEnd && b[jSig] == '0') ++jSig;
            const std::size_t iLen = iEnd - iSig, jLen = jEnd - jSig;
            if (iLen != jLen)
                return iLen < jLen;
            const int cmp = a.compare(iSig, iLen, b, jSig, jLen);
            if (cmp != 0)
                return cmp < 0;
            if (lengthTie == 0 && iEnd - i != jEnd - j)
                lengthTie = (iEnd - i) < (jEnd - j) ? -1 : 1;
            i = iEnd;
            j = jEnd;
        } else {
            if (a[i] != b[j])
                return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
            ++i;
            ++j;
        }
    }
    const bool aDone = i == a.size(), bDone = j == b.size();
    if (aDone != bDone)
        return aDone;  // a prefix sorts first
    if (lengthTie != 0)
        return lengthTie < 0;
    return a < b;
}

namespace {

// '*' matches any run of characters, '?' one character (iterative, with backtracking to the
// last star only, so it is linear-ish and never recursive).
bool globMatch(const std::string& pattern, const std::string& text) {
    std::size_t p = 0, t = 0, starP = std::string::npos, starT = 0;
    while (t < text.size()) {
        if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == text[t])) {
            ++p;
            ++t;
        } else if (p < pattern.size() && pattern[p] == '*') {
            starP = p++;
            starT = t;
        } else if (starP != std::string::npos) {
            p = starP + 1;
            t = ++starT;
        } else {
            return false;
        }
    }
    while (p < pattern.size() && pattern[p] == '*') ++p;
    return p == pattern.size();
}

bool hasWildcard(const std::string& s) {
    return s.find_first_of("*?") != std::string::npos;
}

// A name that says "slice image": such a file that is not one is an error, not noise.
bool hasImageExtension(const fs::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    for (const char* known : {".png", ".jpg", ".jpeg", ".jpe", ".bmp", ".tif", ".tiff"}) {
        if (ext == known)
            return true;
    }
    return false;
}

void sortNatural(std::vector<fs::path>& files) {
    std::sort(files.begin(), files.end(), [](const fs::path& x, const fs::path& y) {
        return naturalLess(x.filename().string(), y.filename().string());
    });
}

}  // namespace

Result<std::vector<fs::path>> listStackFiles(const fs::path& dirOrGlob) {
    std::error_code ec;
    const std::string pattern = dirOrGlob.filename().string();
    const bool glob = hasWildcard(pattern);
    if (!glob && fs::is_regular_file(dirOrGlob, ec)) {
        if (!isSliceImageFile(dirOrGlob)) {
            return makeError(ErrorCode::InvalidFormat, "not a PNG, JPEG, BMP or TIFF image",
                             dirOrGlob);
        }
        return std::vector<fs::path>{dirOrGlob};  // a single image is a one-slice stack
    }
    fs::path dir = glob ? dirOrGlob.parent_path() : dirOrGlob;
    if (dir.empty())
        dir = ".";
    if (hasWildcard(dir.string())) {
        return makeError(ErrorCode::InvalidArgument,
                         "wildcards are only supported in the file-name part of a pattern",
                         dirOrGlob);
    }
    if (!fs::is_directory(dir, ec)) {
        return makeError(
            ErrorCode::NotFound,
            glob ? "the folder of this pattern does not exist" : "no such file or directory",
            dirOrGlob);
    }
    std::vector<fs::path> files;
    for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator();
         it.increment(ec)) {
        const fs::path& path = it->path();
        if (glob && !globMatch(pattern, path.filename().string()))
            continue;
        if (isSliceImageFile(path)) {
            files.push_back(path);
        } else if (std::error_code e2; hasImageExtension(path) && fs::is_regular_file(path, e2)) {
            // Skipping it would close the gap and compress the spacing without a word.
            return makeError(
                ErrorCode::InvalidFormat,
                fs::file_size(path, e2) == 0
                    ? "empty file among the slices; remove it or replace it with the slice"
                    : "not a PNG, JPEG, BMP or TIFF image (unknown magic number) among the "
                      "slices; remove it or replace it with the slice",
                path);
        }  // other files (no image extension) are ignored
    }
    if (ec)
        return makeError(ErrorCode::Io, "cannot list directory: " + ec.message(), dir);
    if (files.empty()) {
        return makeError(ErrorCode::NotFound,
                         glob ? "no PNG/JPEG/BMP/TIFF image matches this pattern"
                              : "the folder holds no PNG/JPEG/BMP/TIFF images",
                         dirOrGlob);
    }
    sortNatural(files);
    return files;
}

Result<Mat3> stackDirectionFromCode(const std::string& code) {
    auto invalid = [&](const std::string& why) {
        return makeError(
            ErrorCode::InvalidArgument,
            "stack orientation \"" + code + "\": " + why +
                "; expected three letters from L/R, P/A, S/I, one per patient axis (e.g. LPS)");
    };
    if (code.size() != 3)
        return invalid("not three letters");
    Mat3 direction;
    bool used[3] = {false, false, false};
    for (int axis = 0; axis < 3; ++axis) {
        const char c =
            static_cast<char>(std::toupper(static_cast<unsigned char>(code[std::size_t(axis)])));
        int world = -1;
        double sign = 1;
        switch (c) {
            case 'L':
                world = 0;
                break;
            case 'R':
                world = 0;
                sign = -1;
                break;
            case 'P':
                world = 1;
                break;
            case 'A':
                world = 1;
                sign = -1;
                break;
            case 'S':
                world = 2;
                break;
            case 'I':
                world = 2;
                sign = -1;
                break;
            default:
                return invalid(std::string("unknown letter '") + code[std::size_t(axis)] + "'");
        }
        if (used[world])
            return invalid("a patient axis is used twice");
        used[world] = true;
        Vec3d column{0, 0, 0};
        column[world] = sign;
        direction.setCol(axis, column);
    }
    return direction;
}

namespace {

std::string describeSlice(const detail::SliceHeader& h) {
    return std::to_string(h.width) + "x" + std::to_string(h.height) + " " +
           std::to_string(h.bitsPerSample) + "-bit";
}

Error multiPageInStack(const fs::path& file, int pages) {
    return makeError(
        ErrorCode::Unsupported,
        "a multi-page TIFF (" + std::to_string(pages) +
            " pages) among single-image slices; give it alone to read its pages as the stack",
        file);
}

Result<detail::SliceHeader> readSliceInto(const fs::path& file,
                                          std::uint64_t maxBytes,
                                          const detail::SliceDestination& destination) {
    LUCENT_ASSIGN_OR_RETURN(const std::vector<std::byte> data, readFile(file, maxBytes));
    return detail::decodeSlice(data, file, maxBytes, destination);
}

}  // namespace

Result<Volume> readImageStack(const fs::path& dirOrGlob, const ReadOptions& options) {
    auto direction =
        stackDirectionFromCode(options.stackOrientation.empty() ? "LPS" : options.stackOrientation);
    if (!direction) {
        Error e = std::move(direction).error();
        e.path = dirOrGlob;
        return e;
    }
    Vec3d spacing{1, 1, 1};
    if (options.spacingMm) {
        spacing = *options.spacingMm;
        for (int a = 0; a < 3; ++a) {
            if (!std::isfinite(spacing[a]) || spacing[a] <= 0) {
                return makeError(ErrorCode::InvalidArgument,
                                 "spacing must be three positive numbers (mm)", dirOrGlob);
            }
        }
    }
    LUCENT_ASSIGN_OR_RETURN(std::vector<fs::path> files, listStackFiles(dirOrGlob));
    if (options.flipSlices)
        std::reverse(files.begin(), files.end());
    if (!options.spacingMm) {
        options.warning(dirOrGlob.string() +
                        ": no spacing given; assuming 1,1,1 mm (use --spacing X,Y,Z)");
    }

    // Slice 0 fixes the size and depth: decode it alone, then allocate the volume and copy it in.
    SliceImage first;
    detail::SliceHeader firstHeader;
    LUCENT_ASSIGN_OR_RETURN(std::vector<std::byte> firstData, readFile(files[0], options.maxBytes));
    {
        LUCENT_ASSIGN_OR_RETURN(
            firstHeader,
            detail::decodeSlice(firstData, files[0], options.maxBytes,
                                [&](const detail::SliceHeader& h) -> Result<std::span<std::byte>> {
                                    first.width = h.width;
                                    first.height = h.height;
                                    first.bitsPerSample = h.bitsPerSample;
                                    first.pixels.assign(h.outputBytes(), std::byte{0});
                                    return std::span<std::byte>(first.pixels);
                                }));
    }
    // A single multi-page TIFF is the whole stack, one page per slice. Among several files a
    // multi-page TIFF would silently contribute only its first page: refused.
    const bool pagesAreSlices = files.size() == 1 && firstHeader.pages > 1;
    if (files.size() > 1 && firstHeader.pages > 1)
        return multiPageInStack(files[0], firstHeader.pages);
    if (!pagesAreSlices)
        firstData = std::vector<std::byte>{};
    const auto nFiles =
        static_cast<std::int64_t>(pagesAreSlices ? firstHeader.pages : files.size());
    VolumeGeometry geometry;
    geometry.dims = {first.width, first.height, nFiles};
    geometry.spacingMm = spacing;
    geometry.originMm = {0, 0, 0};
    geometry.direction = *direction;
    const VoxelType type = first.bitsPerSample == 16 ? VoxelType::UInt16 : VoxelType::UInt8;
    if (auto ok = checkVolumeSize(geometry.dims, type, options.maxBytes); !ok) {
        Error e = ok.error();
        e.path = dirOrGlob;
        return e;
    }
    LUCENT_ASSIGN_OR_RETURN(Volume volume, Volume::create(geometry, type, options.maxBytes));
    const std::size_t sliceBytes = firstHeader.outputBytes();
    std::span<std::byte> voxels = volume.bytes();
    std::memcpy(voxels.data(), first.pixels.data(), sliceBytes);
    first = {};

    // The other slices decode in parallel straight into their k-slice. The reported error is
    // the one of the lowest file index, so it does not depend on thread timing.
    std::vector<std::optional<Error>> errors(static_cast<std::size_t>(nFiles));
    std::atomic<std::int64_t> firstFailure{nFiles};
    std::atomic<bool> cancelled{false};
    std::mutex progressMutex;
    std::int64_t done = 1;
    if (options.progress && !options.progress(1.0 / double(nFiles))) {
        return makeError(ErrorCode::Cancelled, "reading was cancelled", dirOrGlob);
    }
    auto decodeOne = [&](std::int64_t k) {
        if (k == 0 || k > firstFailure.load() || cancelled.load())
            return;
        const fs::path& file = files[pagesAreSlices ? 0 : std::size_t(k)];
        const std::string what = pagesAreSlices ? "page " + std::to_string(k) : "slice";
        const std::string firstWhat =
            pagesAreSlices ? "page 0" : "the first slice " + files[0].filename().string();
        auto destination = [&](const detail::SliceHeader& h) -> Result<std::span<std::byte>> {
            if (!pagesAreSlices && h.pages > 1)
                return multiPageInStack(file, h.pages);
            if (h.width != firstHeader.width || h.height != firstHeader.height ||
                h.bitsPerSample != firstHeader.bitsPerSample) {
                return makeError(ErrorCode::InvalidFormat,
                                 what + " is " + describeSlice(h) + " but " + firstWhat + " is " +
                                     describeSlice(firstHeader) +
                                     "; all slices must have the same size and bit depth",
                                 file);
            }
            return voxels.subspan(std::size_t(k) * sliceBytes, sliceBytes);
        };
        auto result = pagesAreSlices ? detail::decodeTiffPage(firstData, file, options.maxBytes,
                                                              int(k), destination)
                                     : readSliceInto(file, options.maxBytes, destination);
        if (!result) {
            errors[std::size_t(k)] = std::move(result).error();
            std::int64_t current = firstFailure.load();
            while (k < current && !firstFailure.compare_exchange_weak(current, k)) {
            }
            return;
        }
        if (options.progress) {
            std::lock_guard<std::mutex> lock(progressMutex);
            ++done;
            if (!options.progress(double(done) / double(nFiles)))
                cancelled = true;
        }
    };
    parallelFor(nFiles, decodeOne, options.threads);

    for (auto& e : errors) {
        if (e)
            return std::move(*e);
    }
    if (cancelled)
        return makeError(ErrorCode::Cancelled, "reading was cancelled", dirOrGlob);
    if (pagesAreSlices && options.flipSlices) {
        for (std::int64_t k = 0; k < nFiles / 2; ++k) {
            std::swap_ranges(
                voxels.begin() + std::ptrdiff_t(std::size_t(k) * sliceBytes),
                voxels.begin() + std::ptrdiff_t(std::size_t(k + 1) * sliceBytes),
                voxels.begin() + std::ptrdiff_t(std::size_t(nFiles - 1 - k) * sliceBytes));
        }
    }

    volume.info().sourceFormat = "image-stack";
    volume.info().modality = "";
    volume.info().notes.push_back(
        (pagesAreSlices ? std::to_string(nFiles) + " pages of one multi-page TIFF"
                        : std::to_string(nFiles) + " slice image(s) in natural file-name order") +
        (options.flipSlices ? ", reversed" : "") + "; orientation " +
        (options.stackOrientation.empty() ? "LPS" : options.stackOrientation) +
        "; origin not stored in the files, set to 0,0,0");
    return volume;
}

}  // namespace lucent::io
