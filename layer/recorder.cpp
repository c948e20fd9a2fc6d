#include "layer/recorder.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "layer/log.h"
#include "layer/platform.h"

namespace intentbody::layer {
namespace {

// `path` with `suffix` before its extension: rec.csv -> rec-p123.csv.
std::string with_suffix(const std::string& path, const std::string& suffix) {
    const auto dot = path.rfind('.');
    const auto slash = path.find_last_of("/\\");
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + suffix;
    return path.substr(0, dot) + suffix + path.substr(dot);
}

}  // namespace

// Another recorder (another app, or another instance in this app) writing the same file would
// truncate it and write over it: each recording holds an exclusive lock on its file, and a file
// that is locked is left alone for "<name>-p<pid>.csv" (then -p<pid>-2, ...).
std::string Recorder::claim_path(const std::string& path) {
    const std::string pid = "-p" + std::to_string(platform::process_id());
    for (int k = 0; k < 100; ++k) {
        const std::string candidate = k == 0 ? path : with_suffix(path, k == 1 ? pid : pid + "-" + std::to_string(k));
        switch (platform::lock_file(candidate, &lock_)) {
            case platform::FileLock::kCannotOpen: return candidate;  // the writer reports why
            case platform::FileLock::kHeldByOther: continue;
            case platform::FileLock::kLocked:
                if (k > 0) IB_WARN("recording %s is being written by another recorder; recording to %s instead", path.c_str(), candidate.c_str());
                return candidate;
        }
    }
    return path;
}

void Recorder::release_path() {
    platform::unlock_file(lock_);
    lock_ = -1;
}

// The file was deleted under us: what is written now would vanish with it. Start a new file at
// the same path for the rest (its t counts from its own first sample, as any recording's).
void Recorder::recreate_deleted_file() {
    IB_WARN("recording %s was deleted while being written; recording the rest to a new %s", path_.c_str(), path_.c_str());
    writer_.close();
    release_path();
    const std::string path = claim_path(path_);
    std::string err;
    std::vector<std::string> comments = comments_;
    comments.push_back("continued=the previous file was deleted while recording");
    if (!writer_.open(path, comments, &err)) {
        IB_ERROR("recording stopped: %s", err.c_str());
        release_path();
        return;
    }
    path_ = path;
    origin_written_ = false;
}

bool Recorder::start(const std::string& requested, const std::vector<std::string>& comments, std::string* out_error) {
    const std::string path = claim_path(requested);
    if (!writer_.open(path, comments, out_error)) {
        release_path();
        return false;
    }
    comments_ = comments;
    path_ = path;
    next_index_ = buffer_.count();
    stopping_ = false;
    origin_written_ = false;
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
    release_path();
    IB_INFO("recording %s closed: %llu samples written%s", path_.c_str(),
            static_cast<unsigned long long>(written_.load()),
            lost_.load() ? " (some lost: the writer fell behind the tracking buffer or could not write)" : "");
}

void Recorder::drain() {
    const uint64_t n = buffer_.count();
    if (n > next_index_ + TrackingBuffer::kCapacity) {  // fell behind: skip to what is still there
        lost_ += n - TrackingBuffer::kCapacity - next_index_;
        next_index_ = n - TrackingBuffer::kCapacity;
    }
    TrackingSample s;
    for (; next_index_ < n; ++next_index_) {
        if (!buffer_.read(next_index_, &s)) {
            ++lost_;
            continue;
        }
        if (!origin_written_) {  // t in the file counts from here; keep the clock it came from
            char origin[64];
            std::snprintf(origin, sizeof origin, "xr_time_origin_ns=%lld", static_cast<long long>(std::llround(s.t * 1e9)));
            writer_.append_comment(origin);
            origin_written_ = true;
        }
        // Refused (t going backwards, a non-finite value) or no room (the disk is full): dropped whole.
        if (writer_.append(s)) ++written_;
        else ++lost_;
    }
}

void Recorder::run() {
    platform::set_current_thread_name("ib-recorder");
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stopping_) {
        cv_.wait_for(lock, std::chrono::milliseconds(kDrainIntervalMs), [this] { return stopping_; });
        if (stopping_) break;
        lock.unlock();
        if (writer_.is_open() && platform::locked_file_deleted(lock_)) recreate_deleted_file();
        drain();
        // Written out after every drain (one write call per 50 ms, on this thread), so a crash
        // loses at most the samples of the last drain interval.
        if (!writer_.flush()) {
            static LogLimiter limiter(3);
            IB_LOG_LIMITED(limiter, LogLevel::Error, "recording %s: write failed (disk full?); samples are being lost",
                           path_.c_str());
        }
        lock.lock();
    }
}

}  // namespace intentbody::layer
