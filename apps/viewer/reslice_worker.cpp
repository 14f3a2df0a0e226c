#include "reslice_worker.h"

namespace lucent::viewer {

ResliceWorker::ResliceWorker(Done done)
    : done_(std::move(done)), thread_([this](Job& job) { run(job); }) {}

void ResliceWorker::request(std::shared_ptr<const Volume> volume,
                            const mpr::Plane& plane,
                            std::uint64_t generation,
                            std::vector<std::shared_ptr<const segment::LabelMap>> labels,
                            std::shared_ptr<const Volume> overlay,
                            const mpr::ResliceOptions& options) {
    thread_.post(
        Job{std::move(volume), plane, generation, std::move(labels), std::move(overlay), options});
}

int ResliceWorker::completed() const {
    return completed_.load();
}

void ResliceWorker::run(Job& job) {
    auto samples = sampleSlice(*job.volume, job.plane, job.labels, job.overlay.get(), job.options);
    completed_.fetch_add(1);
    done_(job.generation, std::move(samples));
}

}  // namespace lucent::viewer
