// Writes a session's tracking samples to the input-recording CSV from a background thread, so the
// app's frame loop never waits on the disk. The thread drains the tracking buffer every 50 ms and
// flushes at least once per second; stop() drains, flushes and closes (session end / instance
// destroy). RecordingWriter writes whole lines, so a crash never leaves a partial line.
#pragma once
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "inference/recording.h"
#include "layer/tracking_buffer.h"

namespace intentbody {

class Recorder {
public:
    Recorder(const TrackingBuffer& buffer) : buffer_(buffer) {}
    ~Recorder() { stop(); }
    // Opens `path` (comment lines first) and starts the thread. False with `out_error` on failure.
    bool start(const std::string& path, const std::vector<std::string>& comments, std::string* out_error);
    void stop();
    uint64_t samples_written() const { return written_.load(); }
    uint64_t samples_lost() const { return lost_.load(); }

private:
    void run();
    void drain();

    const TrackingBuffer& buffer_;
    RecordingWriter writer_;
    std::string path_;
    std::thread thread_;
    std::mutex mutex_;
    std::condition_variable cv_;
    bool stopping_ = false;
    uint64_t next_index_ = 0;
    std::atomic<uint64_t> written_{0}, lost_{0};
};

}  // namespace intentbody
