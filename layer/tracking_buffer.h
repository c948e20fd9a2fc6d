// Single-producer ring of TrackingSamples. The app thread pushes (never blocks, never allocates);
// any number of reader threads (the estimator worker, the recorder) read by sample index without
// locks. Each slot carries a sequence number (seqlock): a reader that raced the producer, or
// fell more than kCapacity samples behind, gets `false` instead of a torn sample.
#pragma once
#include <array>
#include <atomic>
#include <cstdint>

#include "inference/tracking.h"

namespace intentbody {

class TrackingBuffer {
public:
    static constexpr uint64_t kCapacity = 2048;  // 22 s at 90 Hz

    // Producer (app thread) only.
    void push(const TrackingSample& s) {
        const uint64_t i = count_.load(std::memory_order_relaxed);
        Slot& slot = slots_[i % kCapacity];
        slot.seq.store(2 * i + 1, std::memory_order_relaxed);  // odd: being written
        std::atomic_thread_fence(std::memory_order_release);
        slot.sample = s;
        slot.seq.store(2 * i + 2, std::memory_order_release);
        count_.store(i + 1, std::memory_order_release);
    }

    // Number of samples pushed so far; sample indices are 0 .. count()-1.
    uint64_t count() const { return count_.load(std::memory_order_acquire); }

    // Copies sample `index`; false if it is not written yet or was overwritten meanwhile.
    bool read(uint64_t index, TrackingSample* out) const {
        if (index >= count()) return false;
        const Slot& slot = slots_[index % kCapacity];
        const uint64_t before = slot.seq.load(std::memory_order_acquire);
        if (before != 2 * index + 2) return false;
        *out = slot.sample;
        std::atomic_thread_fence(std::memory_order_acquire);
        return slot.seq.load(std::memory_order_relaxed) == before;
    }

    // The newest sample; false when empty (or, rarely, when the producer overwrote it meanwhile).
    bool latest(TrackingSample* out) const {
        const uint64_t n = count();
        return n > 0 && read(n - 1, out);
    }

private:
    struct Slot {
        std::atomic<uint64_t> seq{0};
        TrackingSample sample;
    };
    std::array<Slot, kCapacity> slots_{};
    std::atomic<uint64_t> count_{0};
};

}  // namespace intentbody
