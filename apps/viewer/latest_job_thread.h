// LatestJobThread<Job>: one worker thread that runs the newest job posted to it. A job posted
// before the previous one started replaces it, so a burst of requests costs the job in
// progress plus the last one, and the posting (UI) thread never waits for a job.
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

namespace lucent::viewer {

template <typename Job>
class LatestJobThread {
public:
    explicit LatestJobThread(std::function<void(Job&)> run)
        : run_(std::move(run)), thread_([this] { loop(); }) {}

    // Drops the pending job and waits for the running one to return: an owner whose jobs can
    // be long stops them first (e.g. by a generation they check).
    ~LatestJobThread() {
        {
            const std::lock_guard lock(mutex_);
            stop_ = true;
            pending_.reset();
        }
        wake_.notify_one();
        thread_.join();
    }
    LatestJobThread(const LatestJobThread&) = delete;
    LatestJobThread& operator=(const LatestJobThread&) = delete;

    void post(Job job) {
        {
            const std::lock_guard lock(mutex_);
            pending_ = std::move(job);
        }
        wake_.notify_one();
    }

    void dropPending() {
        const std::lock_guard lock(mutex_);
        pending_.reset();
    }

private:
    void loop() {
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
            run_(job);
        }
    }

    std::function<void(Job&)> run_;
    std::mutex mutex_;
    std::condition_variable wake_;
    std::optional<Job> pending_;
    bool stop_ = false;
    std::thread thread_;  // last: started after, and joined before, the members above go
};

}  // namespace lucent::viewer
