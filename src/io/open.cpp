#include <lucent/io/dicom.h>
#include <lucent/io/file_util.h>
#include <lucent/io/image_stack.h>
#include <lucent/io/inflate.h>
#include <lucent/io/metaimage.h>
#include <lucent/io/nifti.h>
#include <lucent/io/nrrd.h>
#include <lucent/io/ome_zarr.h>
#include <lucent/io/open.h>
#include <lucent/io/raw.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <fstream>
#include <limits>

namespace lucent::io {

namespace fs = std::filesystem;

const char* toString(Format format) {
    switch (format) {
        case Format::Dicom:
            return "dicom";
        case Format::ImageStack:
            return "image-stack";
        case Format::Nifti:
            return "nifti";
        case Format::Nrrd:
            return "nrrd";
        case Format::MetaImage:
            return "metaimage";
        case Format::Raw:
            return "raw";
        case Format::OmeZarr:
            return "ome-zarr";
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
    if (isGzip(head))
        return inflateForSniffing(head, kSniffBytes);
    head.resize(std::min(head.size(), kSniffBytes));
    return head;
}

bool isGlob(const fs::path& path) {
    const std::string s = path.string();
    return s.find_first_of("*?") != std::string::npos;
}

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

struct DirectoryCensus {
    int dicom = 0;            // DICOM files (any depth once counted recursively)
    int images = 0;           // slice images at the top level (the stack reader reads only that)
    bool imageNamed = false;  // a top-level file named like an image that is not one
    fs::path firstDicom, firstImage;
};

Result<void> countDicom(const fs::path& dir, DirectoryCensus& c, bool belowOnly, int limit) {
    std::error_code ec;
    int looked = 0;
    for (auto it = fs::recursive_directory_iterator(
             dir, fs::directory_options::skip_permission_denied, ec);
         it != fs::recursive_directory_iterator() && looked < limit; it.increment(ec)) {
        if (ec)
            break;
        if ((belowOnly && it.depth() == 0) || !it->is_regular_file(ec))
            continue;
        ++looked;
        if (isDicomFile(it->path()) && c.dicom++ == 0)
            c.firstDicom = it->path();
    }
    if (ec)
        return makeError(ErrorCode::Io, "cannot list directory: " + ec.message(), dir);
    return {};
}

// A folder holding both DICOM files and slice images is read as the kind it holds more of,
// with a warning naming what is ignored; as many of each is refused (docs/formats.md).
Result<Format> detectDirectory(const fs::path& dir, const ReadOptions& options) {
    DirectoryCensus c;
    std::error_code ec;
    for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator();
         it.increment(ec)) {
        std::error_code fileEc;
        if (!it->is_regular_file(fileEc))
            continue;
        const fs::path& p = it->path();
        if (isDicomFile(p)) {
            if (c.dicom++ == 0)
                c.firstDicom = p;
        } else if (isSliceImageFile(p)) {
            if (c.images++ == 0)
                c.firstImage = p;
        } else if (hasImageExtension(p)) {
            c.imageNamed = true;
        }
    }
    if (ec)
        return makeError(ErrorCode::Io, "cannot list directory: " + ec.message(), dir);
    // DICOM below the top level (a patient/study/series tree): a bounded look when there are
    // no images to weigh it against, a full count when there are.
    LUCENT_TRY(countDicom(dir, c, true, c.images > 0 ? std::numeric_limits<int>::max() : 64));
    if (c.images == 0 && c.dicom > 0)
        return Format::Dicom;
    if (c.images > 0 && c.dicom == 0)
        return Format::ImageStack;
    if (c.images == 0) {
        // The stack reader names the file that is called an image but is not one.
        if (c.imageNamed)
            return Format::ImageStack;
        return makeError(ErrorCode::InvalidFormat,
                         "directory holds neither DICOM files nor JPG/PNG/BMP/TIFF slices", dir);
    }
    const std::string counts = std::to_string(c.dicom) + " DICOM file(s) and " +
                               std::to_string(c.images) + " slice image(s)";
    if (c.dicom == c.images) {
        return makeError(ErrorCode::InvalidFormat,
                         "holds " + counts +
                             "; cannot tell which to read (move one kind out, or give a glob "
                             "such as 'dir/*.png')",
                         dir);
    }
    const bool dicom = c.dicom > c.images;
    options.warning(dir.string() + ": " + counts + "; reading the " +
                    (dicom ? "DICOM files" : "slice images") + ", ignoring the " +
                    (dicom ? "images (first: " + c.firstImage.filename().string()
                           : "DICOM files (first: " + c.firstDicom.filename().string()) +
                    ")");
    return dicom ? Format::Dicom : Format::ImageStack;
}

}  // namespace

Result<Format> detectFormat(const fs::path& path, const ReadOptions& options) {
    if (isGlob(path))
        return Format::ImageStack;
    std::error_code ec;
    if (!fs::exists(path, ec))
        return makeError(ErrorCode::NotFound, "no such file or directory", path);
    if (fs::is_directory(path, ec))
        return looksLikeOmeZarr(path) ? Format::OmeZarr : detectDirectory(path, options);
    // Opening a FIFO blocks until a writer comes and a device may never end: refuse both.
    if (!fs::is_regular_file(path, ec)) {
        const auto type = fs::status(path, ec).type();
        const char* kind = type == fs::file_type::fifo     ? "a FIFO"
                           : type == fs::file_type::socket ? "a socket"
                                                           : "a device";
        return makeError(ErrorCode::InvalidFormat,
                         std::string("is ") + kind +
                             ", not a file or folder; Lucent reads volumes from regular files",
                         path);
    }
    if (options.rawDims)
        return Format::Raw;

    const std::vector<std::byte> head = readHead(path);
    if (looksLikeNrrd(head))
        return Format::Nrrd;
    if (looksLikeNifti(head))
        return Format::Nifti;
    if (looksLikeMetaImage(head))
        return Format::MetaImage;
    if (isDicomFile(path))
        return Format::Dicom;
    if (isSliceImageFile(path))
        return Format::ImageStack;
    const std::string ext = path.extension().string();
    if (ext == ".raw" || ext == ".img" || ext == ".bin") {
        return makeError(ErrorCode::InvalidArgument,
                         "raw file needs --raw-dims X,Y,Z and --raw-type (and --spacing, --endian)",
                         path);
    }
    return makeError(
        ErrorCode::InvalidFormat,
        "unrecognised format (expected DICOM, NIfTI, NRRD, MetaImage, an image stack or raw "
        "with --raw-dims)",
        path);
}

Result<Volume> open(const fs::path& path, const ReadOptions& options) {
    LUCENT_ASSIGN_OR_RETURN(const Format format, detectFormat(path, options));
    if (options.spacingMm && format != Format::ImageStack && format != Format::Raw) {
        // Only stacks and raw files lack a spacing of their own; say so rather than ignore it
        // silently.
        options.warning(path.string() + ": --spacing is ignored: " + toString(format) +
                        " files carry their own voxel spacing");
    }
    switch (format) {
        case Format::Dicom:
            return readDicom(path, options);
        case Format::ImageStack:
            return readImageStack(path, options);
        case Format::Nifti:
            return readNifti(path, options);
        case Format::Nrrd:
            return readNrrd(path, options);
        case Format::MetaImage:
            return readMetaImage(path, options);
        case Format::Raw:
            return readRaw(path, options);
        case Format::OmeZarr:
            return readOmeZarr(path, options);
    }
    return makeError(ErrorCode::Internal, "unhandled format", path);
}

Result<void> writeVolume(const Volume& volume, const fs::path& path) {
    const std::string name = path.filename().string();
    auto endsWith = [&](std::string_view suffix) {
        return name.size() >= suffix.size() &&
               name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
    };
    if (endsWith(".nii") || endsWith(".nii.gz"))
        return writeNifti(volume, path);
    if (endsWith(".mha") || endsWith(".mhd"))
        return writeMetaImage(volume, path);
    if (endsWith(".nrrd") || endsWith(".nhdr"))
        return writeNrrd(volume, path);
    if (endsWith(".ome.zarr"))
        return writeOmeZarr(volume, path);
    return makeError(ErrorCode::InvalidArgument,
                     "unknown output extension; use .nii, .nii.gz, .mha, .mhd, .nrrd or .ome.zarr",
                     path);
}

}  // namespace lucent::io
