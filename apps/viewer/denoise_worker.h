// DenoiseWorker: one thread that runs lucent::denoise for the viewer, the newest request
// winning. A new request (or cancel()) stops the filter in progress at its next slice and
// replaces one not yet started, so the UI thread never waits for a filter.
#pragma once

#include <lucent/core/result.h>
#include <lucent/volume/denoise.h>
#include <lucent/volume/volume.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>

#include "latest_job_thread.h"

namespace lucent::viewer {

class DenoiseWorker {
public:
    // Both are called on the worker thread with the request's generation; done also for a
    // cancelled request (ErrorCode::Cancelled), so the owner drops results by generation.
    using Progress = std::function<void(std::uint64_t generation, double fraction)>;
    using Done = std::function<void(std::uint64_t generation, Result<Volume> filtered)>;
    DenoiseWorker(Progress progress, Done done);
    ~DenoiseWorker();  // cancels the filter in progress and waits for it to stop
    DenoiseWorker(const DenoiseWorker&) = delete;
    DenoiseWorker& operator=(const DenoiseWorker&) = delete;

    // Filters `volume` (options.progress is replaced by the worker's); returns the request's
    // generation (> 0, increasing).
    std::uint64_t request(std::shared_ptr<const Volume> volume, DenoiseOptions options);
    // Stops the filter in progress and drops the pending one.
    void cancel();

private:
    struct Job {
        std::shared_ptr<const Volume> volume;
        DenoiseOptions options;
        std::uint64_t generation = 0;
    };
    void run(Job& job);

    Progress progress_;
    Done done_;
    std::atomic<std::uint64_t> latest_{0};  // the newest request; a running job older stops
    LatestJobThread<Job> thread_;           // last: joined before the members above go
};

}  // namespace lucent::viewer
