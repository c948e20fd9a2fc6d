#include "layer/recorder.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "layer/log.h"
#include "layer/platform.h"

namespace intentbody {

bool Recorder::start(const std::string& path, const std::vector<std::string>& comments, std::string* out_error) {
    if (!writer_.open(path, comments, out_error)) return false;
    path_ = path;
    next_index_ = buffer_.count();
    stopping_ = false;
    thread_ = std::thread([this] { run(); });
    return true;
}

void Recorder::stop() {
    if (!thread_.joinable()) return;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stopping_ = true;
    }
    cv_.notify_all();
    thread_.join();
    drain();
    writer_.close();
    IB_INFO("recording %s closed: %llu samples written%s", path_.c_str(),
            static_cast<unsigned long long>(written_.load()),
            lost_.load() ? " (some lost: the writer fell behind the tracking buffer)" : "");
}

void Recorder::drain() {
    const uint64_t n = buffer_.count();
    if (n > next_index_ + TrackingBuffer::kCapacity) {  // fell behind: skip to what is still there
        lost_ += n - TrackingBuffer::kCapacity - next_index_;
        next_index_ = n - TrackingBuffer::kCapacity;
    }
    TrackingSample s;
    for (; next_index_ < n; ++next_index_) {
        if (buffer_.read(next_index_, &s)) {
            if (written_ == 0) {  // t in the file counts from here; keep the clock it came from
                char origin[64];
                std::snprintf(origin, sizeof origin, "xr_time_origin_ns=%lld", static_cast<long long>(std::llround(s.t * 1e9)));
                writer_.append_comment(origin);
            }
            writer_.append(s);
            ++written_;
        } else {
            ++lost_;
        }
    }
}

void Recorder::run() {
    platform::set_current_thread_name("ib-recorder");
    using clock = std::chrono::steady_clock;
    auto last_flush = clock::now();
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stopping_) {
        cv_.wait_for(lock, std::chrono::milliseconds(50), [this] { return stopping_; });
        if (stopping_) break;
        lock.unlock();
        drain();
        if (clock::now() - last_flush >= std::chrono::milliseconds(500)) {
            if (!writer_.flush()) {
                static LogLimiter limiter(3);
                if (limiter.allow()) IB_ERROR("recording %s: write failed (disk full?)", path_.c_str());
            }
            last_flush = clock::now();
        }
        lock.lock();
    }
}

}  // namespace intentbody
