// RoiStatsWorker: ROI statistics (measurements.h roiStats) of large ROIs on a worker thread,
// so that finishing a rectangle or ellipse on a 1024^2 layer (16-19 ms of voxel visits) does
// not stall the UI thread. Jobs run in the order posted (every ROI gets its values, unlike
// the slices' newest-wins reslicing); the result goes back with the job's id.
#pragma once

#include <lucent/volume/volume.h>

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "measurements.h"

namespace lucent::viewer {

class RoiStatsWorker {
public:
    // ROIs spanning at least this many voxels of their layer go to the worker (smaller ones
    // take well under a millisecond on the UI thread, and show at once).
    static constexpr double kAsyncVoxels = 256.0 * 1024;
    // The voxels of its layer an ROI spans (its area over the two smallest spacings' product).
    static double roiVoxels(const Volume& volume, const scene::Measurement& m);

    // Called on the worker thread with the id and the measured item.
    using Done = std::function<void(std::uint64_t id, MeasuredItem item)>;
    explicit RoiStatsWorker(Done done);
    // Drops the jobs not started and waits for the one in progress.
    ~RoiStatsWorker();
    RoiStatsWorker(const RoiStatsWorker&) = delete;
    RoiStatsWorker& operator=(const RoiStatsWorker&) = delete;

    void post(std::uint64_t id, std::shared_ptr<const Volume> volume, scene::Measurement m);

private:
    struct Job {
        std::uint64_t id = 0;
        std::shared_ptr<const Volume> volume;
        scene::Measurement measurement;
    };
    void loop();

    Done done_;
    std::mutex mutex_;
    std::condition_variable wake_;
    std::deque<Job> jobs_;
    bool stop_ = false;
    std::thread thread_;  // last: started after the members above
};

}  // namespace lucent::viewer
