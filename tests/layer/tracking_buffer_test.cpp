// The tracking buffer: a reader thread sees every sample in order while the producer pushes
// (no torn samples), overwritten samples are refused, and push() never allocates.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "layer/tracking_buffer.h"
#include "support/heap_counter.h"

using intentbody::layer::TrackingBuffer;
using intentbody::TrackingSample;

namespace {

TrackingSample sample(uint64_t i) {
    TrackingSample s;
    s.t = double(i);
    s.head.position = Eigen::Vector3f(float(i), float(i), float(i));
    s.left.position = Eigen::Vector3f(float(i), 0, 0);
    s.flags = uint32_t(i % 8);
    return s;
}

TEST(TrackingBuffer, ConcurrentReaderSeesConsistentSamplesInOrder) {
    auto buf = std::make_unique<TrackingBuffer>();
    constexpr uint64_t kN = 200000;
    std::atomic<bool> done{false};
    std::atomic<uint64_t> reader_at{0};
    uint64_t seen = 0, torn = 0, missed = 0;
    std::thread reader([&] {
        uint64_t next = 0;
        TrackingSample s;
        while (!done.load() || next < buf->count()) {
            const uint64_t n = buf->count();
            if (n > next + TrackingBuffer::kCapacity) {
                missed += n - TrackingBuffer::kCapacity - next;
                next = n - TrackingBuffer::kCapacity;
            }
            for (; next < n; ++next) {
                if (!buf->read(next, &s)) {
                    ++missed;
                    continue;
                }
                const bool consistent = s.t == double(next) && s.head.position.x() == float(next) &&
                                        s.head.position.z() == float(next) && s.left.position.x() == float(next) &&
                                        s.flags == next % 8;
                if (!consistent) ++torn;
                ++seen;
            }
            reader_at.store(next);
        }
    });
    for (uint64_t i = 0; i < kN; ++i) {
        while (i > reader_at.load() + TrackingBuffer::kCapacity / 2) std::this_thread::yield();  // stay mostly in reach
        buf->push(sample(i));
    }
    done = true;
    reader.join();
    EXPECT_EQ(torn, 0u);
    EXPECT_EQ(seen + missed, kN);
    EXPECT_GT(seen, kN / 2);
}

TEST(TrackingBuffer, OverwrittenAndFutureSamplesAreRefused) {
    auto buf = std::make_unique<TrackingBuffer>();
    TrackingSample s;
    EXPECT_FALSE(buf->latest(&s));
    for (uint64_t i = 0; i < TrackingBuffer::kCapacity + 10; ++i) buf->push(sample(i));
    EXPECT_FALSE(buf->read(5, &s));                              // overwritten
    EXPECT_FALSE(buf->read(TrackingBuffer::kCapacity + 10, &s));  // not written yet
    ASSERT_TRUE(buf->read(TrackingBuffer::kCapacity + 9, &s));
    EXPECT_EQ(s.t, double(TrackingBuffer::kCapacity + 9));
    ASSERT_TRUE(buf->latest(&s));
    EXPECT_EQ(s.t, double(TrackingBuffer::kCapacity + 9));
}

TEST(TrackingBuffer, PushDoesNotAllocate) {
    HEAP_COUNTER_SKIP_UNDER_SANITIZERS();
    auto buf = std::make_unique<TrackingBuffer>();
    const TrackingSample s = sample(1);
    heap_counter::Region counting;
    for (int i = 0; i < 10000; ++i) buf->push(s);
    TrackingSample out;
    for (int i = 0; i < 100; ++i) buf->read(9999 - i, &out);
    counting.stop();
    EXPECT_EQ(counting.allocations(), 0);
}

}  // namespace
