// The study browser's scan: directories one by one, each series with its thumbnail.
#include "study_scan_worker.h"

#include <lucent/mpr/window_level.h>
#include <lucent/volume/modality_guess.h>

#include <algorithm>
#include <cmath>
#include <system_error>
#include <vector>

namespace lucent::viewer {

namespace fs = std::filesystem;

StudyScanWorker::StudyScanWorker(Found found, Done done)
    : found_(std::move(found)), done_(std::move(done)) {}

StudyScanWorker::~StudyScanWorker() {
    cancel();
    if (thread_.joinable())
        thread_.join();
}

std::uint64_t StudyScanWorker::scan(const fs::path& root, int threads) {
    const std::uint64_t gen = generation_.fetch_add(1) + 1;
    if (thread_.joinable())
        thread_.join();  // returns soon: its listing sees the newer generation and stops
    thread_ = std::thread([this, root, gen, threads] { run(root, gen, threads); });
    return gen;
}

void StudyScanWorker::cancel() {
    generation_.fetch_add(1);
}

QImage StudyScanWorker::thumbnail(const io::DicomSeriesSummary& series, int side) {
    io::ReadOptions options;
    options.singleFile = true;
    options.threads = 1;
    auto read = io::readDicom(series.middleFile, options);
    if (!read)
        return {};
    const Volume& volume = *read;
    const Vec3i dims = volume.dims();
    const std::int64_t k = std::clamp<std::int64_t>(series.middleFrame, 0, dims.z - 1);
    // The window of the image itself (a CT tag gives W400 L40; else its full range).
    const ValueRange range = volume.range();
    const mpr::WindowLevel wl = mpr::defaultWindowLevel(guessModality(volume, range), range);
    const bool invert = volume.info().displayInverted;
    QImage gray(dims.x, dims.y, QImage::Format_Grayscale8);
    for (int j = 0; j < dims.y; ++j) {
        uchar* row = gray.scanLine(j);
        for (int i = 0; i < dims.x; ++i) {
            const std::uint8_t g = mpr::applyWindow(volume.value(i, j, k), wl);
            row[i] = invert ? std::uint8_t(255 - g) : g;
        }
    }
    // Square pixels on screen: the pixel spacing's aspect.
    const double w = dims.x * volume.spacingMm().x;
    const double h = dims.y * volume.spacingMm().y;
    const double scale = side / std::max(w, h);
    return gray.scaled(std::max(1, int(std::lround(w * scale))),
                       std::max(1, int(std::lround(h * scale))), Qt::IgnoreAspectRatio,
                       Qt::SmoothTransformation);
}

void StudyScanWorker::run(fs::path root, std::uint64_t gen, int threads) {
    // The folders to look at: the root, then every folder under it, in name order.
    std::vector<fs::path> dirs{root};
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(
             root, fs::directory_options::skip_permission_denied, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        if (!current(gen))
            break;
        if (it->is_directory(ec))
            dirs.push_back(it->path());
    }
    std::sort(dirs.begin() + 1, dirs.end());
    int looked = 0;
    for (const fs::path& dir : dirs) {
        if (!current(gen))
            break;
        io::ReadOptions options;
        options.readPatientFields = true;  // for the tree only
        options.threads = threads;
        options.progress = [this, gen](double) { return current(gen); };
        auto list = io::listDicomSeries(dir, options, /*recursive=*/false);
        ++looked;
        if (!list)
            continue;  // unreadable folder or cancelled: the next one (or the end)
        for (io::DicomSeriesSummary& s : *list) {
            if (!current(gen))
                break;
            ScannedSeries found;
            found.thumbnail = thumbnail(s);
            found.summary = std::move(s);
            found.directory = dir;
            found_(gen, std::move(found));
        }
    }
    done_(gen, !current(gen), looked);
}

}  // namespace lucent::viewer
