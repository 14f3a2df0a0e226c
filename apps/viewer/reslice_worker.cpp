#include "reslice_worker.h"

namespace lucent::viewer {

ResliceWorker::ResliceWorker(Done done) : done_(std::move(done)), thread_([this] { run(); }) {}

ResliceWorker::~ResliceWorker() {
    {
        const std::lock_guard lock(mutex_);
        stop_ = true;
        pending_.reset();
    }
    wake_.notify_one();
    thread_.join();
}

void ResliceWorker::request(std::shared_ptr<const Volume> volume,
                            const mpr::Plane& plane,
                            std::uint64_t generation,
                            std::vector<std::shared_ptr<const segment::LabelMap>> labels,
                            std::shared_ptr<const Volume> overlay) {
    {
        const std::lock_guard lock(mutex_);
        // An older request not started is dropped.
        pending_ = Job{std::move(volume), plane, generation, std::move(labels), std::move(overlay)};
    }
    wake_.notify_one();
}

int ResliceWorker::completed() const {
    const std::lock_guard lock(mutex_);
    return completed_;
}

void ResliceWorker::run() {
    for (;;) {
        Job job;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [this] { return stop_ || pending_.has_value(); });
            if (stop_)
                return;
            job = std::move(*pending_);
            pending_.reset();
        }
        auto samples = sampleSlice(*job.volume, job.plane, job.labels, job.overlay.get());
        {
            const std::lock_guard lock(mutex_);
            ++completed_;
        }
        done_(job.generation, std::move(samples));
    }
}

}  // namespace lucent::viewer
