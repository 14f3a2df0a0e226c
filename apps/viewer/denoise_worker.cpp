#include "denoise_worker.h"

namespace lucent::viewer {

DenoiseWorker::DenoiseWorker(Progress progress, Done done)
    : progress_(std::move(progress)),
      done_(std::move(done)),
      thread_([this](Job& job) { run(job); }) {}

DenoiseWorker::~DenoiseWorker() {
    latest_.fetch_add(1);  // the running filter stops at its next slice; thread_ then joins
}

std::uint64_t DenoiseWorker::request(std::shared_ptr<const Volume> volume, DenoiseOptions options) {
    const std::uint64_t generation = latest_.fetch_add(1) + 1;
    thread_.post(Job{std::move(volume), std::move(options), generation});
    return generation;
}

void DenoiseWorker::cancel() {
    thread_.dropPending();
    latest_.fetch_add(1);
}

void DenoiseWorker::run(Job& job) {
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

}  // namespace lucent::viewer
