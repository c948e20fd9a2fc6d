// Single-producer ring of TrackingSamples. The app thread pushes (never blocks, never allocates);
// any number of reader threads (the estimator worker, the recorder) read by sample index without
// locks. Each slot is a Seqlock (seqlock.h) whose version is the sample index: a reader that raced
// the producer, or fell more than kCapacity samples behind, gets `false` instead of a torn sample.
// A reader with nothing to read sleeps in wait() until the next push (a futex on Linux: the push
// costs an atomic add, and a wake-up only while a reader sleeps).
#pragma once
#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "estimator/tracking.h"
#include "layer/seqlock.h"

namespace intentbody::layer {

class TrackingBuffer {
public:
    static constexpr uint64_t kCapacity = 2048;  // 22 s at 90 Hz

    // Producer (app thread) only.
    void push(const TrackingSample& s) {
        const uint64_t i = count_.load(std::memory_order_relaxed);
        slots_[i % kCapacity].write(pack(s), i);
        count_.store(i + 1, std::memory_order_release);
        wake_readers();
    }

    // Readers: take signal() before checking count(); wait(seen) returns at once when a push (or
    // wake_readers()) came since, else at the next one. No allocation.
    uint32_t signal() const { return signal_.load(); }
    void wait(uint32_t seen) const { signal_.wait(seen); }
    // Any thread: wakes the sleeping readers without a sample (a reader that is told to stop).
    void wake_readers() const {
        signal_.fetch_add(1);
        signal_.notify_all();
    }

    // Number of samples pushed so far; sample indices are 0 .. count()-1.
    uint64_t count() const { return count_.load(std::memory_order_acquire); }

    // Copies sample `index`; false if it is not written yet or was overwritten meanwhile.
    bool read(uint64_t index, TrackingSample* out) const {
        if (index >= count()) return false;
        Packed p;
        uint64_t version = 0;
        if (!slots_[index % kCapacity].try_read(&p, &version) || version != index) return false;
        *out = unpack(p);
        return true;
    }

    // The newest sample; false when empty (or, rarely, when the producer overwrote it meanwhile).
    bool latest(TrackingSample* out) const {
        const uint64_t n = count();
        return n > 0 && read(n - 1, out);
    }

private:
    // A slot holds the sample as plain floats packed into the seqlock's words.
    struct Packed {
        double t;
        float v[3][7];  // head, left, right: position xyz, orientation xyzw
        uint32_t flags;
    };
    static_assert(sizeof(Packed) % sizeof(uint64_t) == 0 && std::is_trivially_copyable_v<Packed>);
    static Packed pack(const TrackingSample& s) {
        Packed p{};
        p.t = s.t;
        const Pose* poses[3] = {&s.head, &s.left, &s.right};
        for (int k = 0; k < 3; ++k) {
            const Pose& q = *poses[k];
            const float v[7] = {q.position.x(), q.position.y(), q.position.z(), q.orientation.x(),
                                q.orientation.y(), q.orientation.z(), q.orientation.w()};
            std::memcpy(p.v[k], v, sizeof v);
        }
        p.flags = s.flags;
        return p;
    }
    static TrackingSample unpack(const Packed& p) {
        TrackingSample s;
        s.t = p.t;
        Pose* poses[3] = {&s.head, &s.left, &s.right};
        for (int k = 0; k < 3; ++k) {
            const float* v = p.v[k];
            poses[k]->position = Eigen::Vector3f(v[0], v[1], v[2]);
            poses[k]->orientation = Eigen::Quaternionf(v[6], v[3], v[4], v[5]);
        }
        s.flags = p.flags;
        return s;
    }
    std::array<Seqlock<Packed>, kCapacity> slots_{};
    mutable std::atomic<uint32_t> signal_{0};
    std::atomic<uint64_t> count_{0};
};

}  // namespace intentbody::layer
