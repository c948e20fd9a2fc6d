// Handle -> state lookup without a lock on the read side (per-frame calls look up their session
// on every call). Insert/erase take a mutex; lookups scan a fixed array of atomics. Safe because
// OpenXR requires external synchronization between destroying a handle and using it.
#pragma once
#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <vector>

namespace intentbody::layer {

template <typename Handle, typename T, size_t N = 64>
class HandleMap {
public:
    // False when full (the caller logs and carries on without layer state for that handle).
    bool insert(Handle h, T* value) {
        std::lock_guard<std::mutex> lock(mutex_);
        for (auto& e : entries_) {
            if (e.value.load(std::memory_order_relaxed) == nullptr) {
                e.key.store(to_key(h), std::memory_order_relaxed);
                e.value.store(value, std::memory_order_release);
                return true;
            }
        }
        return false;
    }
    T* erase(Handle h) {
        std::lock_guard<std::mutex> lock(mutex_);
        for (auto& e : entries_) {
            T* v = e.value.load(std::memory_order_relaxed);
            if (v && e.key.load(std::memory_order_relaxed) == to_key(h)) {
                e.value.store(nullptr, std::memory_order_release);
                e.key.store(0, std::memory_order_relaxed);
                return v;
            }
        }
        return nullptr;
    }
    // Removes every entry whose value satisfies `pred` and returns their values. `pred` runs under
    // the lock, so it may read any value still in the map: a value is freed by whoever erase()
    // returned it to, which waits for the lock (for_each gives no such guarantee).
    template <typename P>
    std::vector<T*> erase_if(P&& pred) {
        std::vector<T*> out;
        std::lock_guard<std::mutex> lock(mutex_);
        for (auto& e : entries_) {
            T* v = e.value.load(std::memory_order_relaxed);
            if (v && pred(static_cast<const T*>(v))) {
                e.value.store(nullptr, std::memory_order_release);
                e.key.store(0, std::memory_order_relaxed);
                out.push_back(v);
            }
        }
        return out;
    }
    T* find(Handle h) const {
        const uint64_t k = to_key(h);
        if (k == 0) return nullptr;
        for (const auto& e : entries_) {
            T* v = e.value.load(std::memory_order_acquire);
            if (v && e.key.load(std::memory_order_relaxed) == k) return v;
        }
        return nullptr;
    }
    // Lock-free: a value another thread erases meanwhile may be passed to `f` as it is freed, so
    // `f` may read only values whose erasure the caller excludes (the OpenXR rule for its handles).
    template <typename F>
    void for_each(F&& f) const {
        for (const auto& e : entries_)
            if (T* v = e.value.load(std::memory_order_acquire)) f(v);
    }

private:
    static uint64_t to_key(Handle h) {
        if constexpr (std::is_pointer_v<Handle>) return reinterpret_cast<uint64_t>(h);
        else return static_cast<uint64_t>(h);
    }
    struct Entry {
        std::atomic<uint64_t> key{0};
        std::atomic<T*> value{nullptr};
    };
    std::array<Entry, N> entries_{};
    std::mutex mutex_;
};

}  // namespace intentbody::layer
