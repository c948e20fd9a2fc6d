// A seqlock: one value of a trivially copyable T, written by one thread and read by any number
// of threads without locks or allocation. The value is held as relaxed atomic words, so a reader
// racing the writer reads stale or mixed words (never a data race) and the sequence check throws
// them away. Each write carries a version: the sequence is 2 * version + 1 while the write is in
// progress and 2 * version + 2 once it is done, so a reader can also tell which write it copied
// (TrackingBuffer: which sample a ring slot holds).
#pragma once
#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace intentbody::layer {

template <typename T>
class Seqlock {
    static_assert(std::is_trivially_copyable_v<T>);

public:
    // Writer only.
    void write(const T& value, uint64_t version) {
        uint64_t w[kWords] = {};
        std::memcpy(w, &value, sizeof(T));
        seq_.store(2 * version + 1, std::memory_order_relaxed);  // odd: being written
        std::atomic_thread_fence(std::memory_order_release);
        for (size_t i = 0; i < kWords; ++i) words_[i].store(w[i], std::memory_order_relaxed);
        seq_.store(2 * version + 2, std::memory_order_release);
    }

    // Version reported before the first write (the value then reads as all zero bytes).
    static constexpr uint64_t kNotWritten = ~uint64_t(0);

    // One attempt: copies the value and sets *out_version, or returns false when a write raced
    // the copy (then *out is unchanged).
    bool try_read(T* out, uint64_t* out_version) const {
        const uint64_t before = seq_.load(std::memory_order_acquire);
        if (before & 1u) return false;
        uint64_t w[kWords];
        for (size_t i = 0; i < kWords; ++i) w[i] = words_[i].load(std::memory_order_relaxed);
        std::atomic_thread_fence(std::memory_order_acquire);
        if (seq_.load(std::memory_order_relaxed) != before) return false;
        std::memcpy(out, w, sizeof(T));
        *out_version = before == 0 ? kNotWritten : before / 2 - 1;
        return true;
    }

private:
    static constexpr size_t kWords = (sizeof(T) + sizeof(uint64_t) - 1) / sizeof(uint64_t);
    std::atomic<uint64_t> seq_{0};
    std::array<std::atomic<uint64_t>, kWords> words_{};
};

}  // namespace intentbody::layer
