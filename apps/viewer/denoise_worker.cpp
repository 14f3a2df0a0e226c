#include "denoise_worker.h"

namespace lucent::viewer {

DenoiseWorker::DenoiseWorker(Progress progress, Done done)
    : progress_(std::move(progress)), done_(std::move(done)), thread_([this] { run(); }) {}

DenoiseWorker::~DenoiseWorker() {
    {
        const std::lock_guard lock(mutex_);
        stop_ = true;
        pending_.reset();
        latest_.fetch_add(1);  // the running filter stops at its next slice
    }
    wake_.notify_one();
    thread_.join();
}

std::uint64_t DenoiseWorker::request(std::shared_ptr<const Volume> volume, DenoiseOptions options) {
    std::uint64_t generation = 0;
    {
        const std::lock_guard lock(mutex_);
        generation = latest_.fetch_add(1) + 1;
        pending_ = Job{std::move(volume), std::move(options), generation};
    }
    wake_.notify_one();
    return generation;
}

void DenoiseWorker::cancel() {
    const std::lock_guard lock(mutex_);
    pending_.reset();
    latest_.fetch_add(1);
}

void DenoiseWorker::run() {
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
        const std::uint64_t generation = job.generation;
        job.options.progress = [this, generation](double fraction) {
            if (latest_.load() != generation)
                return false;  // superseded or cancelled
            if (progress_)
                progress_(generation, fraction);
            return true;
        };
        auto filtered = denoise(*job.volume, job.options);
        done_(generation, std::move(filtered));
    }
}

}  // namespace lucent::viewer
