// The ROI statistics worker: a queue and one thread.
#include "roi_stats_worker.h"

#include <algorithm>
#include <array>

namespace lucent::viewer {

double RoiStatsWorker::roiVoxels(const Volume& volume, const scene::Measurement& m) {
    const Vec3d& sp = volume.spacingMm();
    std::array<double, 3> s{sp.x, sp.y, sp.z};
    std::sort(s.begin(), s.end());
    return roiAreaMm2(m) / std::max(1e-12, s[0] * s[1]);
}

RoiStatsWorker::RoiStatsWorker(Done done) : done_(std::move(done)), thread_([this] { loop(); }) {}

RoiStatsWorker::~RoiStatsWorker() {
    {
        const std::lock_guard lock(mutex_);
        stop_ = true;
        jobs_.clear();
    }
    wake_.notify_one();
    thread_.join();
}

void RoiStatsWorker::post(std::uint64_t id,
                          std::shared_ptr<const Volume> volume,
                          scene::Measurement m) {
    {
        const std::lock_guard lock(mutex_);
        jobs_.push_back({id, std::move(volume), std::move(m)});
    }
    wake_.notify_one();
}

void RoiStatsWorker::loop() {
    for (;;) {
        Job job;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [this] { return stop_ || !jobs_.empty(); });
            if (stop_)
                return;
            job = std::move(jobs_.front());
            jobs_.pop_front();
        }
        done_(job.id, measure(*job.volume, std::move(job.measurement)));
    }
}

}  // namespace lucent::viewer
