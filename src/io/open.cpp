#include <lucent/io/dicom.h>
#include <lucent/io/file_util.h>
#include <lucent/io/image_stack.h>
#include <lucent/io/metaimage.h>
#include <lucent/io/nifti.h>
#include <lucent/io/nrrd.h>
#include <lucent/io/open.h>
#include <lucent/io/raw.h>

#include <algorithm>
#include <array>
#include <fstream>

namespace lucent::io {

namespace fs = std::filesystem;

const char* toString(Format format) {
    switch (format) {
        case Format::Dicom: return "dicom";
        case Format::ImageStack: return "image-stack";
        case Format::Nifti: return "nifti";
        case Format::Nrrd: return "nrrd";
        case Format::MetaImage: return "metaimage";
        case Format::Raw: return "raw";
    }
    return "unknown";
}

namespace {

constexpr std::size_t kSniffBytes = 4096;

// The first bytes of a file, decompressed if it is gzip (for .nii.gz): a 64 KiB prefix
// inflates to more than the header sniffing needs.
std::vector<std::byte> readHead(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::vector<std::byte> head(std::size_t(1) << 16);
    in.read(reinterpret_cast<char*>(head.data()), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
    if (isGzip(head)) return inflatePrefix(head, kSniffBytes);
    head.resize(std::min(head.size(), kSniffBytes));
    return head;
}

bool isGlob(const fs::path& path) {
    const std::string s = path.string();
    return s.find_first_of("*?") != std::string::npos;
}

Result<Format> detectDirectory(const fs::path& dir) {
    // Look at a bounded number of regular files; DICOM wins over images.
    bool sawImage = false;
    int looked = 0;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir, fs::directory_options::skip_permission_denied, ec);
         it != fs::recursive_directory_iterator() && looked < 64; it.increment(ec)) {
        if (ec) break;
        if (!it->is_regular_file(ec)) continue;
        ++looked;
        if (isDicomFile(it->path())) return Format::Dicom;
        if (it.depth() == 0 && isSliceImageFile(it->path())) sawImage = true;
    }
    if (ec) return makeError(ErrorCode::Io, "cannot list directory: " + ec.message(), dir);
    if (sawImage) return Format::ImageStack;
    return makeError(ErrorCode::InvalidFormat,
                     "directory holds neither DICOM files nor JPG/PNG/BMP/TIFF slices", dir);
}

}  // namespace

Result<Format> detectFormat(const fs::path& path, const ReadOptions& options) {
    if (isGlob(path)) return Format::ImageStack;
    std::error_code ec;
    if (!fs::exists(path, ec)) return makeError(ErrorCode::NotFound, "no such file or directory", path);
    if (fs::is_directory(path, ec)) return detectDirectory(path);
    if (options.rawDims) return Format::Raw;

    const std::vector<std::byte> head = readHead(path);
    if (looksLikeNrrd(head)) return Format::Nrrd;
    if (looksLikeNifti(head)) return Format::Nifti;
    if (looksLikeMetaImage(head)) return Format::MetaImage;
    if (isDicomFile(path)) return Format::Dicom;
    if (isSliceImageFile(path)) return Format::ImageStack;
    const std::string ext = path.extension().string();
    if (ext == ".raw" || ext == ".img" || ext == ".bin") {
        return makeError(ErrorCode::InvalidArgument,
                         "raw file needs --raw-dims X,Y,Z and --raw-type (and --spacing, --endian)", path);
    }
    return makeError(ErrorCode::InvalidFormat,
                     "unrecognised format (expected DICOM, NIfTI, NRRD, MetaImage, an image stack or raw "
                     "with --raw-dims)",
                     path);
}

Result<Volume> open(const fs::path& path, const ReadOptions& options) {
    auto format = detectFormat(path, options);
    if (!format) return std::move(format).error();
    if (options.spacingMm && *format != Format::ImageStack && *format != Format::Raw) {
        // Only stacks and raw files lack a spacing of their own; say so rather than ignore it silently.
        options.warning(path.string() + ": --spacing is ignored: " + toString(*format) +
                        " files carry their own voxel spacing");
    }
    switch (*format) {
        case Format::Dicom: return readDicom(path, options);
        case Format::ImageStack: return readImageStack(path, options);
        case Format::Nifti: return readNifti(path, options);
        case Format::Nrrd: return readNrrd(path, options);
        case Format::MetaImage: return readMetaImage(path, options);
        case Format::Raw: return readRaw(path, options);
    }
    return makeError(ErrorCode::Internal, "unhandled format", path);
}

Result<void> writeVolume(const Volume& volume, const fs::path& path) {
    const std::string name = path.filename().string();
    auto endsWith = [&](std::string_view suffix) {
        return name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
    };
    if (endsWith(".nii") || endsWith(".nii.gz")) return writeNifti(volume, path);
    if (endsWith(".mha") || endsWith(".mhd")) return writeMetaImage(volume, path);
    if (endsWith(".nrrd") || endsWith(".nhdr")) return writeNrrd(volume, path);
    return makeError(ErrorCode::InvalidArgument,
                     "unknown output extension; use .nii, .nii.gz, .mha, .mhd or .nrrd", path);
}

}  // namespace lucent::io
