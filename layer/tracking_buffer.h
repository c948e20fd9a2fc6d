// Single-producer ring of TrackingSamples. The app thread pushes (never blocks, never allocates);
// any number of reader threads (the estimator worker, the recorder) read by sample index without
// locks. Each slot carries a sequence number (seqlock): a reader that raced the producer, or
// fell more than kCapacity samples behind, gets `false` instead of a torn sample. The payload is
// atomic words, so the race itself is well defined (as the estimator worker's seqlock).
#pragma once
#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "estimator/tracking.h"

namespace intentbody::layer {

class TrackingBuffer {
public:
    static constexpr uint64_t kCapacity = 2048;  // 22 s at 90 Hz

    // Producer (app thread) only.
    void push(const TrackingSample& s) {
        const uint64_t i = count_.load(std::memory_order_relaxed);
        Slot& slot = slots_[i % kCapacity];
        slot.seq.store(2 * i + 1, std::memory_order_relaxed);  // odd: being written
        std::atomic_thread_fence(std::memory_order_release);
        const Packed p = pack(s);
        uint64_t w[kWords];
        std::memcpy(w, &p, sizeof p);
        for (size_t k = 0; k < kWords; ++k) slot.words[k].store(w[k], std::memory_order_relaxed);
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
        uint64_t w[kWords];
        for (size_t k = 0; k < kWords; ++k) w[k] = slot.words[k].load(std::memory_order_relaxed);
        std::atomic_thread_fence(std::memory_order_acquire);
        if (slot.seq.load(std::memory_order_relaxed) != before) return false;
        Packed p;
        std::memcpy(&p, w, sizeof p);
        *out = unpack(p);
        return true;
    }

    // The newest sample; false when empty (or, rarely, when the producer overwrote it meanwhile).
    bool latest(TrackingSample* out) const {
        const uint64_t n = count();
        return n > 0 && read(n - 1, out);
    }

private:
    // A slot holds the sample as relaxed atomic words (plain floats packed), so a reader racing the
    // producer reads stale or mixed words, never a data race; the sequence check throws those away.
    struct Packed {
        double t;
        float v[3][7];  // head, left, right: position xyz, orientation xyzw
        uint32_t flags;
    };
    static constexpr size_t kWords = sizeof(Packed) / sizeof(uint64_t);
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
    struct Slot {
        std::atomic<uint64_t> seq{0};
        std::array<std::atomic<uint64_t>, kWords> words{};
    };
    std::array<Slot, kCapacity> slots_{};
    std::atomic<uint64_t> count_{0};
};

}  // namespace intentbody::layer
