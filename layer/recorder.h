// Writes a session's tracking samples to the input-recording CSV from a background thread, so the
// app's frame loop never waits on the disk. The thread drains the tracking buffer every 50 ms and
// writes what it drained out at once; stop() drains, flushes and closes (session end / instance
// destroy). RecordingWriter writes whole lines, so a crash never leaves a partial line, and a
// write cut short (disk full) is finished before anything else is written.
#pragma once
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "estimator/recording.h"
#include "layer/tracking_buffer.h"

namespace intentbody::layer {

class Recorder {
public:
    Recorder(const TrackingBuffer& buffer) : buffer_(buffer) {}
    ~Recorder() { stop(); }
    // Opens `path` (comment lines first) and starts the thread. False with `out_error` on failure.
    // A file another recorder is writing right now is not touched: the recording goes to
    // "<name>-p<pid>.csv" instead (logged; path() names it). A file deleted while being recorded
    // is created again for the rest of the recording (logged).
    bool start(const std::string& path, const std::vector<std::string>& comments, std::string* out_error);
    void stop();
    const std::string& path() const { return path_; }
    uint64_t samples_written() const { return written_.load(); }
    uint64_t samples_lost() const { return lost_.load(); }
    static constexpr int kDrainIntervalMs = 50;

private:
    void run();
    void drain();
    std::string claim_path(const std::string& path);
    void release_path();
    void recreate_deleted_file();

    const TrackingBuffer& buffer_;
    RecordingWriter writer_;
    std::string path_;
    std::vector<std::string> comments_;
    std::thread thread_;
    std::mutex mutex_;
    std::condition_variable cv_;
    bool stopping_ = false;
    bool origin_written_ = false;
    std::intptr_t lock_ = -1;  // the lock on the file while recording (platform::lock_file)
    uint64_t next_index_ = 0;
    std::atomic<uint64_t> written_{0}, lost_{0};
};

}  // namespace intentbody::layer
