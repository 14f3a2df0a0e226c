// StudyScanWorker: lists the DICOM series under a folder on a worker thread for the study
// browser (study_browser.h), one directory at a time (lucent::io::listDicomSeries on its own
// files), so that the series of the first folders show while the rest is scanned. Each series
// comes with a thumbnail of its middle image under its modality's default window. A new scan,
// cancel() or the destructor stops the one in progress (the listing's progress callback
// returns false). Patient fields are read for the browser's tree only; nothing is printed.
#pragma once

#include <lucent/io/dicom.h>

#include <QImage>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>

namespace lucent::viewer {

struct ScannedSeries {
    io::DicomSeriesSummary summary;   // with patientFields
    std::filesystem::path directory;  // the folder whose own files hold these images
    QImage thumbnail;                 // null when the middle image could not be read
};

class StudyScanWorker {
public:
    // Called on the worker thread, with the scan's generation: each series found (a series
    // spread over several folders comes once per folder), then done once (cancelled: false
    // when it ran to the end).
    using Found = std::function<void(std::uint64_t generation, ScannedSeries series)>;
    using Done = std::function<void(std::uint64_t generation, bool cancelled, int directories)>;
    StudyScanWorker(Found found, Done done);
    ~StudyScanWorker();
    StudyScanWorker(const StudyScanWorker&) = delete;
    StudyScanWorker& operator=(const StudyScanWorker&) = delete;

    // Stops the scan in progress and starts one of `root`; returns its generation.
    std::uint64_t scan(const std::filesystem::path& root, int threads = 0);
    void cancel();
    bool current(std::uint64_t generation) const { return generation == generation_.load(); }

    static constexpr int kThumbnailSide = 96;
    // The middle image of a series, windowed by its modality's default, fitted in side x side
    // pixels with the pixel spacing's aspect (null on a read error).
    static QImage thumbnail(const io::DicomSeriesSummary& series, int side = kThumbnailSide);

private:
    void run(std::filesystem::path root, std::uint64_t generation, int threads);

    Found found_;
    Done done_;
    std::atomic<std::uint64_t> generation_{0};
    std::thread thread_;
};

}  // namespace lucent::viewer
