// DICOM series and single-file reading: directory scan (headers only), grouping by
// SeriesInstanceUID, slice ordering by ImagePositionPatient along the slice normal, geometry,
// parallel decoding into the volume buffer, and resampling of sheared (gantry tilt) or
// unevenly spaced stacks onto an orthogonal uniform grid.
#include <lucent/core/parallel.h>
#include <lucent/io/dicom.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <tuple>
#include <utility>

#include "io/dicom_internal.h"
#include "io/reader_limits.h"

namespace lucent::io {

namespace fs = std::filesystem;
using dicom::FileHeader;

namespace {

std::string fmt(double v, int decimals = 3) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
    return buf;
}

struct ScanResult {
    std::vector<FileHeader> images;
    int unreadable = 0;
    std::string firstProblem;
    std::vector<std::string> withoutPixels;  // image headers (Rows, Columns) with no PixelData
};

// Headers of every image file under a directory (recursively, or only the directory's own
// files), in file-name order. Non-DICOM files, directory files (DICOMDIR, Philips DIRFILE) and
// files without pixel data are skipped. `progress` gets the fraction of files looked at and
// cancels the scan by returning false (a folder of thousands of files takes seconds).
Result<ScanResult> scanDirectory(const fs::path& dir,
                                 const ReadOptions& options,
                                 const ProgressFn& progress = {},
                                 bool recursive = true) {
    std::vector<fs::path> paths;
    std::error_code ec;
    if (recursive) {
        for (auto it = fs::recursive_directory_iterator(
                 dir, fs::directory_options::skip_permission_denied, ec);
             it != fs::recursive_directory_iterator(); it.increment(ec)) {
            if (ec)
                break;
            if (it->is_regular_file(ec))
                paths.push_back(it->path());
        }
    } else {
        for (auto it =
                 fs::directory_iterator(dir, fs::directory_options::skip_permission_denied, ec);
             it != fs::directory_iterator(); it.increment(ec)) {
            if (ec)
                break;
            if (it->is_regular_file(ec))
                paths.push_back(it->path());
        }
    }
    if (ec)
        return makeError(ErrorCode::Io, "cannot list directory: " + ec.message(), dir);
    std::sort(paths.begin(), paths.end());

    std::vector<std::optional<Result<FileHeader>>> headers(paths.size());
    std::atomic<bool> cancelled{false};
    std::atomic<std::int64_t> looked{0};
    std::mutex progressMutex;
    parallelFor(
        std::int64_t(paths.size()),
        [&](std::int64_t i) {
            if (cancelled)
                return;
            const fs::path& p = paths[std::size_t(i)];
            if (isDicomFile(p))
                headers[std::size_t(i)] = dicom::readHeader({p, nullptr}, options.maxBytes);
            const std::int64_t n = ++looked;
            if (progress) {
                std::lock_guard lock(progressMutex);
                if (!progress(double(n) / double(paths.size())))
                    cancelled = true;
            }
        },
        options.threads);
    if (cancelled)
        return makeError(ErrorCode::Cancelled, "reading cancelled", dir);

    ScanResult scan;
    for (auto& h : headers) {
        if (!h)
            continue;
        if (!*h) {
            if (scan.unreadable++ == 0)
                scan.firstProblem = h->error().describe();
            continue;
        }
        FileHeader& f = h->value();
        if (f.isDirectoryFile())
            continue;
        if (!f.hasPixelData) {
            // Non-image objects (reports, presentation states) have no Rows/Columns and are
            // not slices; an image header without pixels is a slice missing from the stack.
            if (f.rows > 0 && f.columns > 0)
                scan.withoutPixels.push_back(f.name());
            continue;
        }
        scan.images.push_back(std::move(f));
    }
    return scan;
}

struct Series {
    std::string uid;
    std::vector<const FileHeader*> files;
    std::int64_t images = 0;
};

std::vector<Series> groupSeries(const std::vector<FileHeader>& images) {
    std::map<std::string, Series> byUid;
    for (const FileHeader& f : images) {
        Series& s = byUid[f.seriesUid];
        s.uid = f.seriesUid;
        s.files.push_back(&f);
        s.images += f.frames;
    }
    std::vector<Series> out;
    for (auto& [uid, s] : byUid) out.push_back(std::move(s));
    std::stable_sort(out.begin(), out.end(),
                     [](const Series& a, const Series& b) { return a.images > b.images; });
    return out;
}

// The middle image of a series along its slice normal (instance number, then file name, when
// positions are missing): a multi-frame file's middle frame, or the middle file.
std::pair<const FileHeader*, std::int64_t> middleImage(std::vector<const FileHeader*> files) {
    if (files.size() == 1)
        return {files.front(), files.front()->frames / 2};
    std::optional<Vec3d> normal;
    if (const auto& o = files.front()->orientation) {
        normal = cross(Vec3d{(*o)[0], (*o)[1], (*o)[2]}, Vec3d{(*o)[3], (*o)[4], (*o)[5]});
    }
    const auto key = [&](const FileHeader* f) {
        const double along = normal && f->position ? dot(*f->position, *normal) : 0.0;
        return std::tuple(along, f->instanceNumber, f->name());
    };
    std::stable_sort(files.begin(), files.end(),
                     [&](const FileHeader* a, const FileHeader* b) { return key(a) < key(b); });
    const FileHeader* mid = files[files.size() / 2];
    return {mid, mid->frames / 2};
}

// One 2D image of the stack: a frame of a file and where it is.
struct Slice {
    const FileHeader* file = nullptr;
    std::int64_t frame = 0;
    Vec3d position;
    double along = 0;  // position projected on the slice normal
};

bool finite(const Vec3d& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

struct Frame3 {
    Vec3d row{1, 0, 0};
    Vec3d col{0, 1, 0};
    Vec3d normal{0, 0, 1};
};

// DICOM PS3.3 C.7.6.2.1.1: ImageOrientationPatient is two unit vectors, row then column.
Result<Frame3> orientationOf(const FileHeader& f, const ReadOptions& options) {
    Frame3 fr;
    if (!f.orientation) {
        options.warning(f.name() + ": no ImageOrientationPatient; assuming axial (1,0,0,0,1,0)");
        return fr;
    }
    const auto& o = *f.orientation;
    Vec3d row{o[0], o[1], o[2]}, col{o[3], o[4], o[5]};
    if (!finite(row) || !finite(col)) {
        return makeError(ErrorCode::InvalidFormat, "ImageOrientationPatient is not finite",
                         f.source.path);
    }
    if (length(row) < 1e-6 || length(col) < 1e-6) {
        return makeError(ErrorCode::InvalidFormat, "ImageOrientationPatient has a zero vector",
                         f.source.path);
    }
    row = normalize(row);
    col = normalize(col);
    if (std::abs(dot(row, col)) > 1e-2) {
        return makeError(ErrorCode::InvalidFormat,
                         "ImageOrientationPatient row and column are not perpendicular (dot " +
                             fmt(dot(row, col), 4) + ")",
                         f.source.path);
    }
    col = normalize(col - row * dot(row, col));
    fr.row = row;
    fr.col = col;
    fr.normal = cross(row, col);
    return fr;
}

Result<std::array<double, 2>> pixelSpacingOf(const FileHeader& f, const ReadOptions& options) {
    if (!f.pixelSpacing) {
        options.warning(f.name() + ": no PixelSpacing; assuming 1 mm");
        return std::array<double, 2>{1, 1};
    }
    const auto& ps = *f.pixelSpacing;
    for (double v : ps) LUCENT_TRY(limits::checkSpacing(v, "PixelSpacing", f.source.path));
    return ps;
}

// Spacing between frames of a multi-frame file without per-frame positions.
double frameStep(const FileHeader& f) {
    auto usable = [](double v) { return v >= limits::kMinSpacingMm && v <= limits::kMaxSpacingMm; };
    if (usable(f.spacingBetweenSlices))
        return f.spacingBetweenSlices;
    if (usable(f.sliceThickness))
        return f.sliceThickness;
    return 1.0;
}

Result<std::vector<Slice>> collectSlices(const std::vector<const FileHeader*>& files,
                                         const Frame3& fr,
                                         const std::string& name,
                                         const ReadOptions& options) {
    std::vector<Slice> slices;
    std::int64_t total = 0;
    for (const FileHeader* f : files) total += f->frames;
    bool warnedSpacing = false;
    for (const FileHeader* f : files) {
        for (std::int64_t k = 0; k < f->frames; ++k) {
            Slice s;
            s.file = f;
            s.frame = k;
            if (std::size_t(k) < f->framePositions.size() && f->framePositions[std::size_t(k)]) {
                s.position = *f->framePositions[std::size_t(k)];
            } else if (f->position) {
                if (k > 0 && f->spacingBetweenSlices <= 0 && f->sliceThickness <= 0 &&
                    !warnedSpacing) {
                    options.warning(f->name() +
                                    ": frames have no positions or spacing; assuming 1 mm");
                    warnedSpacing = true;
                }
                s.position = *f->position + fr.normal * (double(k) * frameStep(*f));
            } else if (total == 1 || files.size() == 1) {
                if (k == 0)
                    options.warning(f->name() + ": no ImagePositionPatient; origin set to 0");
                s.position = fr.normal * (double(k) * frameStep(*f));
            } else {
                return makeError(ErrorCode::InvalidFormat,
                                 "no ImagePositionPatient: cannot order the slices of the series",
                                 f->source.path);
            }
            for (int c = 0; c < 3; ++c) {
                LUCENT_TRY(
                    limits::checkPosition(s.position[c], "ImagePositionPatient", f->source.path));
            }
            s.along = dot(s.position, fr.normal);
            slices.push_back(s);
        }
    }
    std::stable_sort(slices.begin(), slices.end(),
                     [](const Slice& a, const Slice& b) { return a.along < b.along; });
    for (std::size_t i = 1; i < slices.size(); ++i) {
        if (slices[i].along - slices[i - 1].along < 1e-3) {
            return makeError(ErrorCode::Unsupported,
                             "two images at the same position " + fmt(slices[i].along) +
                                 " mm along the slice normal (" + slices[i - 1].file->name() +
                                 ", " + slices[i].file->name() +
                                 "): several acquisitions in one series?",
                             name);
        }
    }
    return slices;
}

// Video transfer syntaxes (MPEG-2, MPEG-4, HEVC) keep every frame in one stream of fragments.
bool isVideoSyntax(const std::string& ts) {
    const std::string prefix = "1.2.840.10008.1.2.4.1";
    return ts.size() == prefix.size() + 2 && ts.compare(0, prefix.size(), prefix) == 0;
}

// The header's Rows x Columns x NumberOfFrames x samples x BitsAllocated must fit in what
// PixelData holds, checked before anything is allocated for the frames: a 9 KB file claiming
// a million frames must not allocate gigabytes first. Encapsulated data needs at least one
// fragment per frame (PS3.5 A.4).
Result<void> checkPixelDataHolds(const FileHeader& f) {
    const dicom::PixelDataExtent& px = f.pixelExtent;
    if (!px.present)
        return {};
    const std::string shape = std::to_string(f.columns) + "x" + std::to_string(f.rows) + "x" +
                              std::to_string(f.frames) + " frames";
    if (px.encapsulated) {
        if (!isVideoSyntax(f.transferSyntax) && px.fragments < f.frames) {
            return makeError(ErrorCode::InvalidFormat,
                             "NumberOfFrames is " + std::to_string(f.frames) +
                                 " but the compressed PixelData holds " +
                                 std::to_string(px.fragments) + " fragment(s) (" +
                                 std::to_string(px.bytes) +
                                 " bytes); each frame needs at least one",
                             f.source.path);
        }
        return {};
    }
    // YBR_*_422 stores two samples per pixel instead of three.
    const bool ybr422 = f.photometric.rfind("YBR_FULL_422", 0) == 0 ||
                        f.photometric.rfind("YBR_PARTIAL_422", 0) == 0;
    const double samples = ybr422 ? 2.0 : double(std::max(1, f.samplesPerPixel));
    const double needBits = double(f.rows) * double(f.columns) * double(f.frames) * samples *
                            double(std::max(1, f.bitsAllocated));
    const double need = std::ceil(needBits / 8.0);
    if (double(px.bytes) < need) {
        return makeError(ErrorCode::Truncated,
                         "PixelData holds " + std::to_string(px.bytes) + " bytes, but " + shape +
                             " of " + std::to_string(f.bitsAllocated) + "-bit samples need " +
                             fmt(need, 0),
                         f.source.path);
    }
    return {};
}

// Bytes the decoders hold besides the volume while files decode in parallel: the uncompressed
// grey path reads one frame at a time; GDCM holds the file's pixel data and the decoded frames.
std::uint64_t decodeBufferBytes(const std::vector<const FileHeader*>& files,
                                const ReadOptions& options) {
    std::uint64_t largest = 0;
    for (const FileHeader* f : files) {
        const std::uint64_t frame = std::uint64_t(std::max(0, f->rows)) *
                                    std::uint64_t(std::max(0, f->columns)) *
                                    std::uint64_t(std::max(1, f->samplesPerPixel)) *
                                    std::uint64_t(std::max(1, (f->bitsAllocated + 7) / 8));
        const std::string& ts = f->transferSyntax;
        const bool native =
            ts == "1.2.840.10008.1.2" || ts == "1.2.840.10008.1.2.1" || ts == "1.2.840.10008.1.2.2";
        const bool direct = native && !f->pixelExtent.encapsulated && f->samplesPerPixel == 1 &&
                            (f->bitsAllocated == 8 || f->bitsAllocated == 16) &&
                            (f->photometric == "MONOCHROME1" || f->photometric == "MONOCHROME2");
        largest = std::max(largest, direct ? frame : 2 * frame * std::uint64_t(f->frames));
    }
    const int threads = options.threads > 0 ? options.threads : defaultThreadCount();
    return largest * std::min<std::uint64_t>(std::uint64_t(threads), files.size());
}

// --max-memory bounds the peak: the volume(s) plus the decoders' buffers.
Result<void> checkPeak(std::uint64_t volumeBytes,
                       std::uint64_t decodeBytes,
                       const ReadOptions& options,
                       const std::string& name) {
    if (volumeBytes > options.maxBytes || decodeBytes > options.maxBytes - volumeBytes) {
        return makeError(ErrorCode::TooLarge,
                         "reading needs " + std::to_string((volumeBytes + decodeBytes) >> 20) +
                             " MiB at its peak (" + std::to_string(volumeBytes >> 20) +
                             " MiB of voxels, " + std::to_string(decodeBytes >> 20) +
                             " MiB of decoding buffers), more than the " +
                             std::to_string(options.maxBytes >> 20) +
                             " MiB memory limit (raise it with --max-memory)",
                         name);
    }
    return {};
}

Result<void> checkConsistent(const std::vector<const FileHeader*>& files, const std::string& name) {
    const FileHeader& a = *files.front();
    if (a.rows <= 0 || a.columns <= 0) {
        return makeError(ErrorCode::InvalidFormat,
                         "Rows is " + std::to_string(a.rows) + " and Columns " +
                             std::to_string(a.columns) +
                             ": an image needs at least one row and one column",
                         a.source.path);
    }
    for (const FileHeader* f : files) {
        if (f->rows != a.rows || f->columns != a.columns ||
            f->samplesPerPixel != a.samplesPerPixel || f->bitsAllocated != a.bitsAllocated ||
            f->pixelRepresentation != a.pixelRepresentation) {
            return makeError(ErrorCode::Unsupported,
                             "images of different size or pixel format in one series (" + a.name() +
                                 " vs " + f->name() + ")",
                             name);
        }
        // MONOCHROME1 and MONOCHROME2 slices would need opposite grey ramps in one volume.
        if ((f->photometric == "MONOCHROME1") != (a.photometric == "MONOCHROME1")) {
            return makeError(ErrorCode::Unsupported,
                             "MONOCHROME1 and MONOCHROME2 images in one series (" + a.name() +
                                 " is " + a.photometric + ", " + f->name() + " is " +
                                 f->photometric + ")",
                             name);
        }
        if (f->orientation && a.orientation) {
            for (int i = 0; i < 6; ++i) {
                if (std::abs((*f->orientation)[std::size_t(i)] - (*a.orientation)[std::size_t(i)]) >
                    1e-3) {
                    return makeError(ErrorCode::Unsupported,
                                     "images with different orientations in one series (" +
                                         a.name() + " vs " + f->name() + ")",
                                     name);
                }
            }
        }
    }
    return {};
}

// Decodes every slice's frame into dst(k) on options.threads threads, reporting progress.
Result<void> decodeSlices(const std::vector<Slice>& slices,
                          const dicom::PixelPlan& plan,
                          const std::function<void*(std::int64_t)>& dst,
                          const ReadOptions& options) {
    // Group the targets by file so each file is read once.
    std::map<const FileHeader*, std::vector<dicom::FrameTarget>> byFile;
    std::vector<const FileHeader*> order;
    for (std::size_t k = 0; k < slices.size(); ++k) {
        auto& v = byFile[slices[k].file];
        if (v.empty())
            order.push_back(slices[k].file);
        v.push_back({slices[k].frame, dst(std::int64_t(k))});
    }
    std::vector<std::optional<Error>> errors(order.size());
    std::atomic<std::int64_t> done{0};
    std::atomic<bool> cancelled{false};
    std::mutex progressMutex;
    parallelFor(
        std::int64_t(order.size()),
        [&](std::int64_t i) {
            if (cancelled)
                return;
            const FileHeader* f = order[std::size_t(i)];
            auto r = dicom::decodeFrames(*f, plan, byFile[f], options.maxBytes);
            if (!r)
                errors[std::size_t(i)] = r.error();
            if (options.progress) {
                // Count under the lock so the reported fractions never go backwards.
                std::lock_guard lock(progressMutex);
                const std::int64_t n = ++done;
                if (!options.progress(double(n) / double(order.size())))
                    cancelled = true;
            }
        },
        options.threads);
    for (auto& e : errors) {
        if (e)
            return *e;
    }
    if (cancelled)
        return makeError(ErrorCode::Cancelled, "reading cancelled");
    return {};
}

struct StackShape {
    bool sheared = false;
    bool uneven = false;
    double tiltDeg = 0;
    double minStep = 0, maxStep = 0, medianStep = 0;
    std::vector<double> u, v;  // in-plane offsets of each slice from slice 0 (mm, row/col)
};

StackShape analyseStack(const std::vector<Slice>& slices,
                        const Frame3& fr,
                        const std::array<double, 2>& ps) {
    StackShape s;
    const std::size_t n = slices.size();
    s.u.resize(n);
    s.v.resize(n);
    double maxOffsetPx = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const Vec3d d = slices[k].position - slices[0].position;
        s.u[k] = dot(d, fr.row);
        s.v[k] = dot(d, fr.col);
        maxOffsetPx = std::max({maxOffsetPx, std::abs(s.u[k]) / ps[1], std::abs(s.v[k]) / ps[0]});
    }
    if (n < 2)
        return s;
    s.sheared = maxOffsetPx > 0.05;
    const double height = slices[n - 1].along - slices[0].along;
    s.tiltDeg = std::atan2(std::hypot(s.u[n - 1], s.v[n - 1]), height) * 180.0 / M_PI;
    std::vector<double> steps;
    for (std::size_t k = 1; k < n; ++k) steps.push_back(slices[k].along - slices[k - 1].along);
    std::vector<double> sorted = steps;
    std::sort(sorted.begin(), sorted.end());
    s.minStep = sorted.front();
    s.maxStep = sorted.back();
    s.medianStep = sorted[sorted.size() / 2];
    // Relative tolerance of 1% of the median step (scanners round positions to ~1e-4 mm).
    const double tol = std::max(0.01 * s.medianStep, 1e-4);
    s.uneven = s.maxStep - s.medianStep > tol || s.medianStep - s.minStep > tol;
    return s;
}

// Gantry tilts are at most about 30 degrees. The resampled grid keeps the slice size, so a
// stack shifted in-plane by more than half the image would lose most of its top or bottom
// slices (content outside the grid), and a tilt above 45 degrees means the positions and
// ImageOrientationPatient disagree rather than a tilted gantry: both are refused.
constexpr double kMaxTiltDeg = 45.0;
constexpr double kMaxShiftFraction = 0.5;

Result<void> checkShear(const StackShape& shape, const VolumeGeometry& g, const std::string& name) {
    if (!shape.sheared)
        return {};
    double fraction = 0;
    for (std::size_t k = 0; k < shape.u.size(); ++k) {
        fraction = std::max({fraction, std::abs(shape.u[k]) / (double(g.dims.x) * g.spacingMm.x),
                             std::abs(shape.v[k]) / (double(g.dims.y) * g.spacingMm.y)});
    }
    if (shape.tiltDeg <= kMaxTiltDeg && fraction <= kMaxShiftFraction)
        return {};
    return makeError(ErrorCode::Unsupported,
                     "slices sheared by " + fmt(shape.tiltDeg, 1) + " deg, shifting in-plane by " +
                         fmt(100 * fraction, 0) +
                         "% of the image over the stack; resampling is limited to " +
                         fmt(kMaxTiltDeg, 0) +
                         " deg and half the image (ImagePositionPatient and "
                         "ImageOrientationPatient disagree?)",
                     name);
}

// Resamples the stack (float, one frame per slice) onto an orthogonal uniform grid: for each
// output voxel, bilinear in each neighbouring input slice at the same world point projected
// along the normal, then linear along the stack.
template <class T>
void resampleInto(Volume& out,
                  const std::vector<float>& stack,
                  const std::vector<Slice>& slices,
                  const StackShape& shape,
                  const std::array<double, 2>& ps,
                  double stepMm,
                  int threads) {
    const std::int64_t nx = out.dims().x, ny = out.dims().y, nz = out.dims().z;
    const std::int64_t plane = nx * ny;
    float pad = std::numeric_limits<float>::infinity();
    for (float v : stack) pad = std::min(pad, v);
    auto data = out.voxels<T>();
    const double base = slices[0].along;
    auto sampleSlice = [&](std::size_t s, double fi, double fj) -> double {
        if (fi < -1e-6 || fj < -1e-6 || fi > double(nx - 1) + 1e-6 || fj > double(ny - 1) + 1e-6) {
            return pad;
        }
        fi = std::clamp(fi, 0.0, double(nx - 1));
        fj = std::clamp(fj, 0.0, double(ny - 1));
        const std::int64_t i0 = std::min<std::int64_t>(std::int64_t(fi), nx - 2 < 0 ? 0 : nx - 2);
        const std::int64_t j0 = std::min<std::int64_t>(std::int64_t(fj), ny - 2 < 0 ? 0 : ny - 2);
        const std::int64_t i1 = std::min(i0 + 1, nx - 1), j1 = std::min(j0 + 1, ny - 1);
        const double ti = fi - double(i0), tj = fj - double(j0);
        const float* p = stack.data() + std::int64_t(s) * plane;
        const double a = p[j0 * nx + i0] * (1 - ti) + p[j0 * nx + i1] * ti;
        const double b = p[j1 * nx + i0] * (1 - ti) + p[j1 * nx + i1] * ti;
        return a * (1 - tj) + b * tj;
    };
    parallelFor(
        nz,
        [&](std::int64_t k) {
            const double t = base + double(k) * stepMm;
            // The input slices a, b = a+1 around t along the normal.
            std::size_t b =
                std::size_t(std::lower_bound(slices.begin(), slices.end(), t,
                                             [](const Slice& s, double x) { return s.along < x; }) -
                            slices.begin());
            b = std::clamp<std::size_t>(b, 1, slices.size() - 1);
            const std::size_t a = b - 1;
            double w = (t - slices[a].along) / (slices[b].along - slices[a].along);
            w = std::clamp(w, 0.0, 1.0);
            T* dst = data.data() + k * plane;
            for (std::int64_t j = 0; j < ny; ++j) {
                for (std::int64_t i = 0; i < nx; ++i) {
                    const double va = w < 1 ? sampleSlice(a, double(i) - shape.u[a] / ps[1],
                                                          double(j) - shape.v[a] / ps[0])
                                            : 0.0;
                    const double vb = w > 0 ? sampleSlice(b, double(i) - shape.u[b] / ps[1],
                                                          double(j) - shape.v[b] / ps[0])
                                            : 0.0;
                    const double v = va * (1 - w) + vb * w;
                    if constexpr (std::is_same_v<T, float>) {
                        dst[j * nx + i] = float(v);
                    } else {
                        dst[j * nx + i] =
                            T(std::clamp(std::nearbyint(v), double(std::numeric_limits<T>::min()),
                                         double(std::numeric_limits<T>::max())));
                    }
                }
            }
        },
        threads);
}

// A float volume whose values all turn out to be integers in int16 range is stored as int16
// (the header's BitsStored range was too wide to decide before decoding).
Volume narrowToInt16(Volume vol, std::uint64_t maxBytes) {
    // Both volumes are alive while copying: narrow only if the pair fits the memory limit.
    if (vol.bytes().size() + vol.bytes().size() / 2 > maxBytes)
        return vol;
    auto src = vol.voxels<float>();
    for (float v : src) {
        if (!(v >= -32768.0f && v <= 32767.0f) || v != std::floor(v))
            return vol;
    }
    auto narrowR = Volume::create(vol.geometry(), VoxelType::Int16, maxBytes);
    if (!narrowR)
        return vol;
    Volume narrow = std::move(narrowR).value();
    auto dst = narrow.voxels<std::int16_t>();
    for (std::size_t i = 0; i < src.size(); ++i) dst[i] = std::int16_t(src[i]);
    return narrow;
}

void fillInfo(Volume& vol, const FileHeader& first) {
    vol.info().modality = first.modality;
    vol.info().seriesDescription = first.description;
    vol.info().seriesInstanceUid = first.seriesUid;
    vol.info().sourceFormat = "dicom";
    vol.info().photometric = first.photometric;
    vol.info().displayInverted = first.photometric == "MONOCHROME1";
}

// Patient-identifying fields leave the reader only when asked (`lucent info --show-phi`).
Result<Volume> withPatientFields(Result<Volume> volume,
                                 const dicom::Source& source,
                                 const ReadOptions& options) {
    if (volume && options.readPatientFields)
        volume->info().patientFields = dicom::readPatientFields(source);
    return volume;
}

// Builds the volume from the image files of one series (or one file).
Result<Volume> assemble(const std::vector<const FileHeader*>& files,
                        const std::string& name,
                        const ReadOptions& options) {
    LUCENT_TRY(checkConsistent(files, name));
    const FileHeader& first = *files.front();
    // Pixel formats Lucent refuses are refused before any geometry warning is printed.
    LUCENT_ASSIGN_OR_RETURN(const dicom::PixelPlan plan, dicom::planPixels(files, name));
    LUCENT_ASSIGN_OR_RETURN(const Frame3 fr, orientationOf(first, options));
    LUCENT_ASSIGN_OR_RETURN(const auto ps, pixelSpacingOf(first, options));  // [row, column] mm
    // Every file's PixelData must hold its frames, and the series as a whole must fit the
    // memory limit, before the slice list or the volume is allocated.
    std::int64_t totalFrames = 0;
    for (const FileHeader* f : files) {
        LUCENT_TRY(checkPixelDataHolds(*f));
        totalFrames += f->frames;
    }
    if (auto size =
            checkVolumeSize({first.columns, first.rows, totalFrames}, plan.type, options.maxBytes);
        !size) {
        Error e = std::move(size).error();
        e.path = name;
        return e;
    }
    LUCENT_ASSIGN_OR_RETURN(const std::vector<Slice> slices,
                            collectSlices(files, fr, name, options));
    const std::int64_t nSlices = std::int64_t(slices.size());
    const StackShape shape = analyseStack(slices, fr, ps);

    VolumeGeometry g;
    g.dims = {first.columns, first.rows, nSlices};
    g.spacingMm = {ps[1], ps[0], 1.0};
    g.originMm = slices[0].position;
    g.direction = Mat3::fromColumns(fr.row, fr.col, fr.normal);
    if (nSlices == 1) {
        g.spacingMm.z = frameStep(first);
    } else {
        g.spacingMm.z = (slices.back().along - slices.front().along) / double(nSlices - 1);
    }
    const std::int64_t plane = g.dims.x * g.dims.y;
    LUCENT_TRY(checkShear(shape, g, name));

    const std::uint64_t decodeBytes = decodeBufferBytes(files, options);
    if (!shape.sheared && !shape.uneven) {
        LUCENT_TRY(
            checkPeak(std::uint64_t(plane) * std::uint64_t(nSlices) * bytesPerVoxel(plan.type),
                      decodeBytes, options, name));
        auto volR = Volume::create(g, plan.type, options.maxBytes);
        if (!volR) {
            Error e = std::move(volR).error();
            if (e.path.empty())
                e.path = name;
            return e;
        }
        Volume vol = std::move(volR).value();
        std::byte* base = vol.bytes().data();
        const std::size_t bpv = bytesPerVoxel(plan.type);
        LUCENT_TRY(decodeSlices(
            slices, plan,
            [&](std::int64_t k) -> void* { return base + std::size_t(k * plane) * bpv; }, options));
        if (plan.mayNarrowToInt16)
            vol = narrowToInt16(std::move(vol), options.maxBytes);
        fillInfo(vol, first);
        if (plan.luminance)
            vol.info().notes.push_back("colour images converted to luminance");
        return vol;
    }

    // Sheared and/or uneven: decode the stack as float, then resample.
    std::string why;
    if (shape.uneven) {
        why = "uneven slice spacing: steps along the normal from " + fmt(shape.minStep) + " to " +
              fmt(shape.maxStep) + " mm (median " + fmt(shape.medianStep) + " mm)";
        if (options.unevenSlices == UnevenSlicePolicy::Refuse) {
            return makeError(ErrorCode::Unsupported,
                             why + "; refusing to stack them (uneven-slice policy is Refuse)",
                             name);
        }
    }
    const double stepMm = shape.uneven ? shape.medianStep : g.spacingMm.z;
    const double height = slices.back().along - slices.front().along;
    VolumeGeometry og = g;
    og.spacingMm.z = stepMm;
    // Bounded before the conversion to an integer: a slice far from the others would
    // otherwise imply billions of slices (or overflow).
    const double outSlices = std::floor(height / stepMm + 0.5) + 1;
    constexpr double kMaxSlicesPerInput = 64;
    if (!(outSlices <= kMaxSlicesPerInput * double(nSlices)) ||
        !(stepMm >= limits::kMinSpacingMm)) {
        return makeError(ErrorCode::InvalidFormat,
                         "slices span " + limits::number(height) +
                             " mm along the normal: resampling onto a " + fmt(stepMm) +
                             " mm grid would make " + limits::number(outSlices) + " slices from " +
                             std::to_string(nSlices) + " (slice positions are corrupt?)",
                         name);
    }
    og.dims.z = std::int64_t(outSlices);
    // Peak: the float stack and the resampled volume are alive together.
    const std::uint64_t stackBytes = std::uint64_t(plane) * std::uint64_t(nSlices) * sizeof(float);
    const std::uint64_t outBytes =
        std::uint64_t(plane) * std::uint64_t(og.dims.z) * bytesPerVoxel(plan.type);
    if (stackBytes > options.maxBytes || outBytes > options.maxBytes - stackBytes) {
        return makeError(ErrorCode::TooLarge,
                         "resampling needs " + std::to_string((stackBytes + outBytes) >> 20) +
                             " MiB (the decoded stack and the resampled volume), more than the " +
                             std::to_string(options.maxBytes >> 20) +
                             " MiB memory limit (raise it with --max-memory)",
                         name);
    }
    LUCENT_TRY(checkPeak(stackBytes + outBytes, decodeBytes, options, name));
    auto outR = Volume::create(og, plan.type, options.maxBytes);
    if (!outR) {
        Error e = std::move(outR).error();
        if (e.path.empty())
            e.path = name;
        return e;
    }
    Volume out = std::move(outR).value();
    std::vector<float> stack(std::size_t(plane * nSlices));
    dicom::PixelPlan floatPlan = plan;
    floatPlan.type = VoxelType::Float32;
    LUCENT_TRY(decodeSlices(
        slices, floatPlan, [&](std::int64_t k) -> void* { return stack.data() + k * plane; },
        options));
    switch (plan.type) {
        case VoxelType::UInt8:
            resampleInto<std::uint8_t>(out, stack, slices, shape, ps, stepMm, options.threads);
            break;
        case VoxelType::Int16:
            resampleInto<std::int16_t>(out, stack, slices, shape, ps, stepMm, options.threads);
            break;
        case VoxelType::UInt16:
            resampleInto<std::uint16_t>(out, stack, slices, shape, ps, stepMm, options.threads);
            break;
        case VoxelType::Float32:
            resampleInto<float>(out, stack, slices, shape, ps, stepMm, options.threads);
            break;
    }
    fillInfo(out, first);
    if (shape.sheared) {
        const std::string what =
            "gantry tilt " + fmt(shape.tiltDeg, 1) + " deg: resampled onto an orthogonal grid";
        out.info().notes.push_back(what);
        options.warning(name + ": " + what);
    }
    if (shape.uneven) {
        const std::string what = why + ": resampled onto a uniform " + fmt(stepMm) +
                                 " mm grid (the median step), " + std::to_string(og.dims.z) +
                                 " slices from " + std::to_string(nSlices);
        out.info().notes.push_back(what);
        options.warning(name + ": " + what);
    }
    if (plan.luminance)
        out.info().notes.push_back("colour images converted to luminance");
    return out;
}

Result<Volume> readSingle(const dicom::Source& source, const ReadOptions& options) {
    if (!source.memory && !isDicomFile(source.path)) {
        return makeError(ErrorCode::InvalidFormat,
                         "not a DICOM file (no DICM preamble and no data set at the start)",
                         source.path);
    }
    LUCENT_ASSIGN_OR_RETURN(const FileHeader h, dicom::readHeader(source, options.maxBytes));
    if (h.isDirectoryFile()) {
        return makeError(
            ErrorCode::Unsupported,
            "a DICOM directory file (DICOMDIR) holds no image; open its folder instead",
            source.path);
    }
    if (!h.hasPixelData) {
        if (h.pixelExtent.present && (h.rows <= 0 || h.columns <= 0)) {
            return makeError(ErrorCode::InvalidFormat,
                             "Rows is " + std::to_string(h.rows) + " and Columns " +
                                 std::to_string(h.columns) +
                                 ": an image needs at least one row and one column",
                             source.path);
        }
        if (h.rows <= 0 || h.columns <= 0) {
            return makeError(ErrorCode::InvalidFormat, "not an image: no Rows/Columns or PixelData",
                             source.path);
        }
        return makeError(ErrorCode::InvalidFormat, "no PixelData", source.path);
    }
    return withPatientFields(assemble({&h}, source.path.string(), options), source, options);
}

}  // namespace

Result<std::vector<DicomSeriesSummary>> listDicomSeries(const fs::path& directory,
                                                        const ReadOptions& options,
                                                        bool recursive) {
    std::error_code ec;
    if (!fs::is_directory(directory, ec)) {
        return makeError(ErrorCode::NotFound, "not a directory", directory);
    }
    LUCENT_ASSIGN_OR_RETURN(const ScanResult scan,
                            scanDirectory(directory, options, options.progress, recursive));
    std::vector<DicomSeriesSummary> out;
    for (const Series& s : groupSeries(scan.images)) {
        DicomSeriesSummary d;
        d.seriesInstanceUid = s.uid;
        d.description = s.files.front()->description;
        d.modality = s.files.front()->modality;
        d.imageCount = int(s.images);
        d.rows = s.files.front()->rows;
        d.columns = s.files.front()->columns;
        d.studyInstanceUid = s.files.front()->studyUid;
        d.studyDescription = s.files.front()->studyDescription;
        const auto [file, frame] = middleImage(s.files);
        d.middleFile = file->source.path;
        d.middleFrame = frame;
        if (options.readPatientFields)
            d.patientFields = dicom::readPatientFields(s.files.front()->source);
        out.push_back(std::move(d));
    }
    return out;
}

// One file of a series: the series it belongs to, from the files beside it (not below: the
// folder may be a large tree). A multi-frame file, a file alone in its series or a series that
// cannot be assembled is read as the file alone.
Result<Volume> readSeriesOfFile(const fs::path& path, const ReadOptions& options) {
    if (!isDicomFile(path))
        return readSingle({path, nullptr}, options);  // its error message
    auto hR = dicom::readHeader({path, nullptr}, options.maxBytes);
    if (!hR || hR->frames > 1 || !hR->hasPixelData || hR->seriesUid.empty())
        return readSingle({path, nullptr}, options);
    const ProgressFn cancelOnly = [&options](double) {
        return !options.progress || options.progress(0);
    };
    LUCENT_ASSIGN_OR_RETURN(
        const ScanResult scan,
        scanDirectory(path.parent_path().empty() ? fs::path(".") : path.parent_path(), options,
                      cancelOnly, false));
    std::vector<const FileHeader*> files;
    for (const FileHeader& f : scan.images) {
        if (f.seriesUid == hR->seriesUid)
            files.push_back(&f);
    }
    if (files.size() < 2)
        return readSingle({path, nullptr}, options);
    auto volume =
        withPatientFields(assemble(files, path.string(), options), files.front()->source, options);
    if (!volume) {
        if (options.progress && !options.progress(0))
            return volume;  // cancelled
        options.warning(path.string() + ": its series cannot be read (" + volume.error().message +
                        "); reading the file alone");
        return readSingle({path, nullptr}, options);
    }
    volume->info().notes.push_back("read the series of " + std::to_string(files.size()) +
                                   " files that " + path.filename().string() +
                                   " belongs to (single-file reading reads only it)");
    return volume;
}

Result<Volume> readDicom(const fs::path& path, const ReadOptions& options) {
    std::error_code ec;
    if (!fs::exists(path, ec))
        return makeError(ErrorCode::NotFound, "no such file or directory", path);
    if (!fs::is_directory(path, ec)) {
        return options.singleFile ? readSingle({path, nullptr}, options)
                                  : readSeriesOfFile(path, options);
    }

    const ProgressFn cancelOnly = [&options](double) {
        return !options.progress || options.progress(0);
    };
    LUCENT_ASSIGN_OR_RETURN(const ScanResult scan, scanDirectory(path, options, cancelOnly));
    if (scan.unreadable > 0) {
        options.warning(path.string() + ": skipped " + std::to_string(scan.unreadable) +
                        " unreadable DICOM file(s), first: " + scan.firstProblem);
    }
    if (!scan.withoutPixels.empty()) {
        std::string names;
        for (std::size_t i = 0; i < scan.withoutPixels.size() && i < 3; ++i) {
            names += (i ? ", " : "") + scan.withoutPixels[i];
        }
        if (scan.withoutPixels.size() > 3)
            names += ", ...";
        options.warning(path.string() + ": skipped " + std::to_string(scan.withoutPixels.size()) +
                        " image file(s) without PixelData (" + names + ")");
    }
    const std::vector<Series> series = groupSeries(scan.images);
    if (series.empty()) {
        return makeError(ErrorCode::InvalidFormat, "no DICOM image files in the directory", path);
    }
    const Series* chosen = &series.front();
    if (options.seriesUid) {
        chosen = nullptr;
        std::string known;
        for (const Series& s : series) {
            if (s.uid == *options.seriesUid)
                chosen = &s;
            if (!known.empty())
                known.append(", ");
            known.append(s.uid).append(" (").append(std::to_string(s.images)).append(" images)");
        }
        if (!chosen) {
            return makeError(ErrorCode::InvalidArgument,
                             "no series " + *options.seriesUid + "; available: " + known, path);
        }
    } else if (series.size() > 1) {
        options.warning(path.string() + ": " + std::to_string(series.size()) +
                        " series found; reading " + chosen->uid + " (" +
                        std::to_string(chosen->images) + " images, the most)");
    }
    return withPatientFields(assemble(chosen->files, path.string(), options),
                             chosen->files.front()->source, options);
}

Result<Volume> readDicomBuffer(std::span<const std::byte> data,
                               const ReadOptions& options,
                               const fs::path& name) {
    auto bytes = std::make_shared<const std::string>(reinterpret_cast<const char*>(data.data()),
                                                     data.size());
    return readSingle({name, bytes}, options);
}

}  // namespace lucent::io
