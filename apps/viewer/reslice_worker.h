// ResliceWorker: one thread that reslices for a slice view, the newest request winning. A
// request replaces one not yet started, so a burst of wheel notches costs the slice in
// progress plus the last one, and the UI thread never waits for a reslice of a large volume.
#pragma once

#include <lucent/core/result.h>
#include <lucent/mpr/plane.h>
#include <lucent/mpr/reslice.h>
#include <lucent/volume/volume.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "latest_job_thread.h"
#include "slice_layers.h"

namespace lucent::viewer {

class ResliceWorker {
public:
    // Called on the worker thread with the request's generation, the slice and the layers'
    // samples on it.
    using Done = std::function<void(std::uint64_t generation, SliceSamples samples)>;
    // Destroying it finishes the reslice in progress and drops the pending one.
    explicit ResliceWorker(Done done);

    void request(std::shared_ptr<const Volume> volume,
                 const mpr::Plane& plane,
                 std::uint64_t generation,
                 std::vector<std::shared_ptr<const segment::LabelMap>> labels = {},
                 std::shared_ptr<const Volume> overlay = {},
                 const mpr::ResliceOptions& options = {});
    // Reslices done so far (tests: a burst of requests is coalesced).
    int completed() const;

private:
    struct Job {
        std::shared_ptr<const Volume> volume;
        mpr::Plane plane;
        std::uint64_t generation = 0;
        std::vector<std::shared_ptr<const segment::LabelMap>> labels;
        std::shared_ptr<const Volume> overlay;
        mpr::ResliceOptions options;
    };
    void run(Job& job);

    Done done_;
    std::atomic<int> completed_{0};
    LatestJobThread<Job> thread_;  // last: joined before the members above go
};

}  // namespace lucent::viewer
