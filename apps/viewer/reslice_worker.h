// ResliceWorker: one thread that reslices for a slice view, the newest request winning. A
// request replaces one not yet started, so a burst of wheel notches costs the slice in
// progress plus the last one, and the UI thread never waits for a reslice of a large volume.
#pragma once

#include <lucent/core/result.h>
#include <lucent/mpr/plane.h>
#include <lucent/mpr/reslice.h>
#include <lucent/volume/volume.h>

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "slice_layers.h"

namespace lucent::viewer {

class ResliceWorker {
public:
    // Called on the worker thread with the request's generation, the slice and the layers'
    // samples on it.
    using Done = std::function<void(std::uint64_t generation, SliceSamples samples)>;
    explicit ResliceWorker(Done done);
    ~ResliceWorker();  // finishes the reslice in progress, drops the pending one
    ResliceWorker(const ResliceWorker&) = delete;
    ResliceWorker& operator=(const ResliceWorker&) = delete;

    void request(std::shared_ptr<const Volume> volume,
                 const mpr::Plane& plane,
                 std::uint64_t generation,
                 std::vector<std::shared_ptr<const segment::LabelMap>> labels = {},
                 std::shared_ptr<const Volume> overlay = {});
    // Reslices done so far (tests: a burst of requests is coalesced).
    int completed() const;

private:
    struct Job {
        std::shared_ptr<const Volume> volume;
        mpr::Plane plane;
        std::uint64_t generation = 0;
        std::vector<std::shared_ptr<const segment::LabelMap>> labels;
        std::shared_ptr<const Volume> overlay;
    };
    void run();

    Done done_;
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    std::optional<Job> pending_;
    bool stop_ = false;
    int completed_ = 0;
    std::thread thread_;
};

}  // namespace lucent::viewer
